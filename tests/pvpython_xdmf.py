"""Run by ParaView's pvpython (tests/test_paraview_xdmf.py): opens an XDMF
file with ParaView's XDMF reader and prints, as one JSON line, each time
step's time, point count, the bounds of its points and its point arrays
(name, components, range of the first component).

    pvpython tests/pvpython_xdmf.py RUN.xdmf
"""
import json
import sys

from paraview import servermanager
from paraview.simple import UpdatePipeline, XDMFReader

reader = XDMFReader(FileNames=[sys.argv[1]])
steps = []
for t in reader.TimestepValues:
    UpdatePipeline(time=t, proxy=reader)
    data = servermanager.Fetch(reader)
    block = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
    points = block.GetPointData()
    arrays = {}
    for k in range(points.GetNumberOfArrays()):
        a = points.GetArray(k)
        arrays[a.GetName()] = [a.GetNumberOfComponents(), list(a.GetRange(0))]
    steps.append({"time": t, "points": block.GetNumberOfPoints(), "bounds": list(block.GetBounds()),
                  "arrays": arrays})
print(json.dumps(steps))
