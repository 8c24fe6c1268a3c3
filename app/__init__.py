"""windcomp: wind compensation for launching unguided, fin-stabilised rockets."""

__version__ = "0.1.0"
