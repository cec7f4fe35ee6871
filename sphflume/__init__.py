"""sphflume: an Incompressible SPH numerical flume (Tan, Cheng, Xie & Shao 2015)."""

__version__ = "0.1.0"
