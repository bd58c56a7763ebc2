"""imcgen: a code generator for the IMC protocol."""

__version__ = "0.1.0"
