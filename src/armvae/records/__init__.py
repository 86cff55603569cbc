"""What the repository keeps as data: finished studies (docs/results/) and measurements
(docs/measurements.csv), and the pages of docs/ filled in from them."""
