"""Code generation: the layout layer (wire decisions made once for every language),
rendering (Jinja2, banners, writing trees), the generator run (``generate``), the docs
pages, and the backends (``imcgen.codegen.backends``), which add only naming and type maps.
"""
