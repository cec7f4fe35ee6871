"""Input and output of a run: checkpoints, the files a person opens, the figures."""
