"""Oracles that fflight is held to: :mod:`fflight.oracle.mesa`, Mesa's fixed-function GL.

Importing this package imports no OpenGL; :func:`fflight.oracle.mesa.available` does.
"""
