"""Notes rendered from the numbers a study runner computed (one module per kind)."""
