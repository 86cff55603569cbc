"""What a trained run is, for every stage after training: the autoencoders and their loss, and the
files that hold their weights (model.pt, resume.pt)."""
