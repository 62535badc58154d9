"""Infrastructure: nothing here is the model.

* `executor`: independent jobs in this process, local workers or a Dask cluster;
* `outputs`: output files checked up front and written whole or not at all;
* `provenance`: what a record was made with (versions, CPU);
* `gl`: the OpenGL backend for offscreen rendering, chosen before MuJoCo loads one.
"""
