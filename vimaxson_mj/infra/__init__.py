"""Infrastructure: nothing here is the model.

* `executor`: independent jobs in this process, local workers or a Dask cluster (a failed
  or timed-out job becomes a `Failure`);
* `outputs`: output files checked up front (a regular file or none, one writer) and
  written whole or not at all;
* `interrupts`: SIGINT and SIGTERM stop a command once; the save that follows runs whole;
* `command`: how a command line ends (stopped, an output that cannot be written, done);
* `provenance`: what a record was made with (versions, CPU);
* `gl`: the OpenGL backend for offscreen rendering, chosen before MuJoCo loads one.
"""
