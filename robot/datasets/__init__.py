"""Training datasets: the forward-model collection (fm), the inverse-model collection (im), and
the dataset folder they share: manifest, sequence files, resuming (folder)."""
