"""Falsecolour pictures: sensor values over the scene geometry (pyvista), and of HDR pictures.

pyvista is imported only inside the modules that draw (``plan_map``, ``picture_map``,
``scene_mesh``); :mod:`daylum.results.gridvalues` and :mod:`daylum.viz.palette` are plain numpy
and are also used by :mod:`daylum.report`.
"""
