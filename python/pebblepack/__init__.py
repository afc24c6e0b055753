"""pebblepack: random close packings of spheres (Jodrey–Tory, Gan, Kamlah & Reimann 2010).

This package holds the Python side of pebblepack. Submodules:

- ``pebblepack.figures``: draws the profiles, histograms, cross-sections and projections of an
  analysis directory written by ``pebblepack analyze`` (run it as
  ``python3 -m pebblepack.figures DIR``). It needs matplotlib and numpy, which are imported
  only when that submodule is.

The compiled C++ bindings will live here as a submodule too. Importing ``pebblepack`` itself is
kept light on purpose: it imports nothing heavy.
"""
