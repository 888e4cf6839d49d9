"""Opens flotsam XDMF files with ParaView's reader and checks what it sees against the HDF5 file itself:
every frame's time, its particle count, and at the first, middle and last frame the positions and
pressures row by row (the XDMF reads each frame as a hyperslab of /frames/<field>). Run with ParaView's
`pvbatch`:

    pvbatch tools/check_xdmf_paraview.py RUN.xdmf [RUN.xdmf ...]
"""
import os
import re
import sys

import h5py
import numpy as np
from paraview.simple import UpdatePipeline, XDMFReader, servermanager
from vtk.util.numpy_support import vtk_to_numpy


def fetch(reader, time):
    UpdatePipeline(time=time, proxy=reader)
    data = servermanager.Fetch(reader)
    return data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data


def check(path):
    text = open(path).read()
    h5_name = re.search(r">([^<>:]+):/frames/position<", text).group(1)
    with h5py.File(os.path.join(os.path.dirname(path) or ".", h5_name), "r", swmr=True) as f:
        fr = f["frames"]
        times, offset, count = fr["time"][:], fr["offset"][:], fr["count"][:]
        dim = fr["position"].shape[1]
        reader = XDMFReader(FileNames=[path])
        reader.UpdatePipelineInformation()
        seen = list(reader.TimestepValues)
        problems = []
        if len(seen) != len(times) or not np.allclose(seen, times, rtol=0, atol=1e-9):
            problems.append(f"ParaView sees {len(seen)} frames, the file holds {len(times)}")
        for k in sorted({0, len(times) // 2, len(times) - 1}):
            data = fetch(reader, times[k])
            rows = slice(int(offset[k]), int(offset[k] + count[k]))
            points = vtk_to_numpy(data.GetPoints().GetData())[:, :dim]
            pd = data.GetPointData()
            names = [pd.GetArray(i).GetName() for i in range(pd.GetNumberOfArrays())]
            if len(points) != count[k]:
                problems.append(f"frame {k}: {len(points)} points, the file's frame has {count[k]}")
                continue
            if not np.array_equal(points, fr["position"][rows]):
                problems.append(f"frame {k}: the positions differ from the file's rows")
            if "pressure" in fr and ("pressure" not in names or
                                     not np.array_equal(vtk_to_numpy(pd.GetArray("pressure")), fr["pressure"][rows])):
                problems.append(f"frame {k}: the pressures differ from the file's rows (arrays {names})")
        print(f"{path}: {len(seen)} frames, last t = {seen[-1]:.4g} s, {count[-1]} particles in the last; "
              + ("positions and pressures match the file" if not problems else "; ".join(problems)))
        return not problems


def main():
    failed = sum(0 if check(path) else 1 for path in sys.argv[1:])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
