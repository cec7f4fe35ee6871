"""Input and output of a run: checkpoints, the files a person opens, run.log, the folder's
lock and the provenance of a run."""
