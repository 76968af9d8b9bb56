"""Looking at results: the renderer (its GL context from :mod:`facerig.gl`, MikkTSpace
tangents, float maps, studio lights or an HDR environment, fixed to the camera or the head),
turntables as a frame source, a head's motion and sinks (PNG sequence, movies, contact
sheet, progress bar), drawn in one process or on workers, still views, pictures of flat
maps, contact sheets, the review page and its check in headless Chromium.

May import, of facerig: ``engine`` and everything below it (``errors``, ``maps``, ``io``,
``curves``, ``rig``), ``heads`` (meshes, shapes, surfaces), ``gl`` and ``workers``. Heavy
libraries (pyrender, trimesh, matplotlib, Dask) are imported inside the functions that need
them.
"""
