"""facerig: expression-driven facial wrinkle animation through compounded normal maps."""

__version__ = "0.1.0"
