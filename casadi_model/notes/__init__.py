"""Renderers of notes.md, one module per study kind."""
