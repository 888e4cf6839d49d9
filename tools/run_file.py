"""Reading a flotsam run's HDF5 file (docs/output.md) from Python.

    import run_file
    with run_file.open_run("run.h5") as f:
        for name in run_file.frame_names(f):      # "000000", "000001", ...
            fr = run_file.frame(f, name)
            x, t = fr["position"], fr.time       # that frame's rows of /frames/position, its time (s)

The frames are stored one after the other in each /frames dataset; frame k is rows offset[k] to
offset[k] + count[k]. The file is opened for single-writer/multiple-reader reading, which works while the
run is still writing it and on the file of a run that was killed.
"""
import h5py


def open_run(path):
    """The run's file, read-only (SWMR reading)."""
    return h5py.File(path, "r", swmr=True)


def frame_names(f):
    """The frames' names, in order: their index, six digits."""
    return [f"{k:06d}" for k in range(len(f["frames"]["time"]))]


class Frame:
    """One frame: fr["position"] and the other fields (that frame's rows), "kind" in fr, fr.time."""

    def __init__(self, f, name):
        g = f["frames"]
        k = int(name)
        self._g = g
        self.name = name
        self.time = float(g["time"][k])
        self.attrs = {"time": self.time}
        first = int(g["offset"][k])
        self._rows = slice(first, first + int(g["count"][k]))

    def __contains__(self, field):
        return field in self._g and field not in ("time", "offset", "count")

    def __getitem__(self, field):
        if field not in self:
            raise KeyError(f"the frames have no field '{field}'")
        return self._g[field][self._rows]


def frame(f, name):
    return Frame(f, name)
