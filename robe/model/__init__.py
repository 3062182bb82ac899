"""The learned cloth dynamics model and its training (paper Sec. III-B)."""
