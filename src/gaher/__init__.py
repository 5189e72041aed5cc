"""GA-tuned DDPG + HER: a reproduction pipeline for Sehgal et al., IRC 2019."""

__version__ = "0.1.0"
