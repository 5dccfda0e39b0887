#!/usr/bin/env python3
"""Convert a NOAA WMM coefficient file (WMM.COF) into GeographicLib's magnetic-model format.

Usage: make_wmm.py WMM.COF NAME OUT_DIR
Writes OUT_DIR/NAME.wmm (metadata) and OUT_DIR/NAME.wmm.cof (binary: an 8-character ID, then for
the main field and its secular variation: int32 N, int32 M, the cosine coefficients C(n,m) and
the sine coefficients S(n,m) as little-endian doubles, ordered by m then n, Schmidt
semi-normalised, nT and nT/year).
"""
import struct
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    cof, name, out_dir = sys.argv[1:]
    with open(cof) as f:
        header = f.readline().split()
        epoch, model, release = float(header[0]), header[1], header[2]
        g, h, gt, ht = {}, {}, {}, {}
        for line in f:
            cells = line.split()
            if len(cells) < 6 or cells[0].startswith("9999"):
                break
            n, m = int(cells[0]), int(cells[1])
            g[n, m], h[n, m], gt[n, m], ht[n, m] = map(float, cells[2:6])
    N = max(n for n, _ in g)
    ident = (model.replace("-", "") + "A")[:8].ljust(8, "X")

    def block(cc, ss):
        data = struct.pack("<ii", N, N)
        cs = [cc.get((n, m), 0.0) for m in range(N + 1) for n in range(m, N + 1)]
        sn = [ss.get((n, m), 0.0) for m in range(1, N + 1) for n in range(m, N + 1)]
        return data + struct.pack("<%dd" % len(cs), *cs) + struct.pack("<%dd" % len(sn), *sn)

    with open(f"{out_dir}/{name}.wmm.cof", "wb") as f:
        f.write(ident.encode())
        f.write(block(g, h))
        f.write(block(gt, ht))
    month, day, year = release.split("/")
    with open(f"{out_dir}/{name}.wmm", "w") as f:
        f.write(f"""WMMF-1
# {model}, converted from NOAA/NCEI's public-domain WMM.COF by scripts/make_wmm.py
Name            {name}
Description     World Magnetic Model {model[4:]}
URL             https://www.ncei.noaa.gov/products/world-magnetic-model
Publisher       National Oceanic and Atmospheric Administration
ReleaseDate     {year}-{month}-{day}
ConversionDate  2026-12-13
DataVersion     1
Radius          6371200
NumModels       1
Epoch           {epoch:.1f}
DeltaEpoch      5
MinTime         {epoch:.1f}
MaxTime         {epoch + 5:.1f}
MinHeight       -1000
MaxHeight       850000
Normalization   Schmidt
ByteOrder       Little
ID              {ident}
""")


if __name__ == "__main__":
    main()
