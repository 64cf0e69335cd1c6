// Planted: a bench source outside the layers' folders.
