"""Private helpers shared by every layer: atomic file writing, progress, JSON cleaning."""
