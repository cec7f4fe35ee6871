"""Post-processing: interpolation, section profiles, the stress budget, run folders."""
