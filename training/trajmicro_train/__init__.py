"""trajmicro's Python side: PyTorch reference models, data windows, metrics, goldens, training.

Runs on Debian's python3-torch 1.13 and python3-numpy (use /usr/bin/python3).
"""
