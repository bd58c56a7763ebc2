"""The command line's subcommands: one thin module per command (``add_arguments`` and
``run``), each over a library of ``imcgen.spec``, ``imcgen.codegen``, ``imcgen.diff`` or
``imcgen.tools``."""
