"""XDMF sidecars so that ParaView/VisIt open the HDF5 snapshots directly.

The sidecar ``snapshot.xmf`` describes the particles as a polyvertex grid whose geometry is
``particles/position`` and whose attributes are the scalar and vector datasets.
"""
from __future__ import annotations

import os

from sph.particles import FIELDS, OPTIONAL_FIELDS


def write_xdmf(h5_path: str, n: int, dim: int, fields: list[str]) -> str:
    table = dict(FIELDS)
    table.update(OPTIONAL_FIELDS)
    name = os.path.basename(h5_path)
    geometry = "XYZ" if dim == 3 else ("XY" if dim == 2 else "X")
    lines = [
        '<?xml version="1.0" ?>',
        '<Xdmf Version="3.0">',
        "  <Domain>",
        '    <Grid Name="particles" GridType="Uniform">',
        f'      <Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>',
    ]
    if dim == 1:
        lines.append('      <Geometry GeometryType="X">')
    else:
        lines.append(f'      <Geometry GeometryType="{geometry}">')
    lines += [
        f'        <DataItem Dimensions="{n} {dim}" NumberType="Float" Precision="8" '
        f'Format="HDF">{name}:/particles/position</DataItem>',
        "      </Geometry>",
    ]
    for field in fields:
        if field == "position" or field not in table:
            continue
        shape = table[field][0]
        if len(shape) == 2:
            continue  # tensors: not shown as XDMF attributes
        kind = "Vector" if len(shape) == 1 else "Scalar"
        dims = f"{n} {dim}" if len(shape) == 1 else f"{n}"
        number = "Int" if field in ("id", "material_id") else "Float"
        precision = "8"
        lines += [
            f'      <Attribute Name="{field}" AttributeType="{kind}" Center="Node">',
            f'        <DataItem Dimensions="{dims}" NumberType="{number}" '
            f'Precision="{precision}" Format="HDF">{name}:/particles/{field}</DataItem>',
            "      </Attribute>",
        ]
    lines += ["    </Grid>", "  </Domain>", "</Xdmf>", ""]
    path = os.path.splitext(h5_path)[0] + ".xmf"
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path
