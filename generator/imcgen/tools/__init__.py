"""The applications built on the generated runtime (the ``imc`` package): logs
(``imcgen.tools.log``), the network (``netpkg``), the live preview, and the Python
packages generated for a spec (``packages``). They import the generator; nothing in the
generator imports them."""
