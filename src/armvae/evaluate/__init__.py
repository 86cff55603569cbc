"""Stage 3, evaluation: the metrics, a coder's scores on a test split, the reference encoders,
and the metrics table that gathers every row."""
