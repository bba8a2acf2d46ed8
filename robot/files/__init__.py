"""File helpers: crash-safe writes (atomic), YAML, .npz archives and images, each read the one
safe way with errors that name the file."""
