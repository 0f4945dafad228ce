#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/<target>/ from the bundled data (cut small) and the
bad inputs of the tests (fuzz/README.md). Deterministic; rerun after changing it:
    /usr/bin/python3 fuzz/make_seeds.py
Every seed is <= 64 KiB, every target's corpus <= 1 MiB. Files named reg-* are regression
inputs of fixed crashes and are kept as they are."""
import glob, gzip, hashlib, json, os, re, struct, zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
SPLIT = b"\n--fcv-fuzz-next-file--\n"
MAX_SEED = 64 * 1024


def raw(path, n):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read(n)


def text(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def put(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    if len(data) > MAX_SEED:
        data = data[:MAX_SEED]
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def clean(target):
    d = os.path.join(CORPUS, target)
    for f in glob.glob(os.path.join(d, "*")):
        if not os.path.basename(f).startswith("reg-") and os.path.basename(f) != "README":
            os.remove(f)


# ---- NRRD -------------------------------------------------------------------------------
def nrrd_header(type_="uint8", sizes="4 4 4", extra="", endian=True, encoding="raw", magic="NRRD0004"):
    h = f"{magic}\n# fuzz seed\ntype: {type_}\ndimension: 3\nsizes: {sizes}\n"
    if endian:
        h += "endian: little\n"
    h += f"encoding: {encoding}\n" + extra
    return h


def nrrd_seeds():
    for t in ("nrrd", "nrrd_detached", "nrrd_gzip"):
        clean(t)
    neg = raw("datasets/neghip/neghip_64x64x64_uint8.raw", 4096)[2000:2064]
    head = raw("datasets/headsq_vtk/headsq_64x64x93_int16le.raw", 64 * 64 * 2 * 40)[-64:]
    f32 = struct.pack("<16f", *[i * 0.5 - 3 for i in range(16)])
    f64be = struct.pack(">8d", *[i * 1.25 for i in range(8)])
    cases = {
        "neghip_u8": (nrrd_header("uint8", "4 4 4", "spacings: 1 1 1\n", endian=False), neg),
        "headsq_i16": (nrrd_header("short", "4 4 2", "spacings: 3.2 3.2 1.5\n"), head),
        "float_dirs": (nrrd_header("float", "2 2 4", "space dimension: 3\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,2)\nspace origin: (1,-2,3.5)\n"), f32),
        "double_big": (nrrd_header("double", "2 2 2", "spacings: 1 2 3\n", endian=False).replace("encoding", "endian: big\nencoding"), f64be),
        "u16_lineskip": (nrrd_header("uint16", "2 2 2", "line skip: 1\nkinds: domain domain domain\nkey:=value\n"), b"skipped line\n" + bytes(range(16))),
        "i32_byteskip": (nrrd_header("int32", "2 2 1", "byte skip: -1\ncontent: seed\n"), b"\0" * 5 + struct.pack("<4i", -7, 0, 7, 2**31 - 1)),
        "labels_u8": (nrrd_header("uchar", "2 2 2", "", endian=False, magic="NRRD0001"), bytes([0, 1, 2, 3, 0, 1, 2, 3])),
        "nan_float": (nrrd_header("float", "2 1 1"), struct.pack("<2f", 1.0, float("nan"))),
    }
    # bad inputs of tests/datasets/test_readers.cpp
    bad = {
        "bad_dim2": "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 2 2\nencoding: raw\n",
        "bad_noendian": "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n",
        "bad_rotated": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0.5,0) (0,1,0) (0,0,1)\nencoding: raw\n",
        "bad_int64": "NRRD0004\ntype: long long\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n",
        "bad_huge": "NRRD0004\ntype: double\ndimension: 3\nsizes: 2147483647 2147483647 2147483647\nendian: little\nencoding: raw\n",
        "bad_twice": "NRRD0004\ntype: uint8\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n",
        "bad_unknown": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\nfoo: bar\n",
        "bad_magic": "NRRD0009\ntype: uint8\n",
        "bad_list": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: LIST\n",
        "bad_both_spacing": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nspacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nencoding: raw\n",
        "bad_zero_size": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 0 1 1\nencoding: raw\n",
        "bad_neg_spacing": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nspacings: -1 1 nan\nencoding: raw\n",
        "bad_encoding": "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: bzip2\n",
    }
    for name, (h, data) in cases.items():
        put("nrrd", name, h.encode() + b"\n" + data)
        put("nrrd", name + "_short", h.encode() + b"\n" + data[: len(data) // 2])
        put("nrrd_detached", name, h.encode() + b"data file: in.raw\n" + SPLIT + data)
        gh = h.replace("encoding: raw", "encoding: gzip")
        if "byte skip: -1" not in gh:
            put("nrrd_gzip", name, gh.encode() + b"data file: in.raw.gz\n" + SPLIT + b"\0" + data)
            put("nrrd_gzip", name + "_stream", gh.encode() + b"data file: in.raw.gz\n" + SPLIT + b"\1" + gzip.compress(data, mtime=0))
            put("nrrd_gzip", name + "_attached", gh.encode() + b"\n" + gzip.compress(data, mtime=0))
    put("nrrd_detached", "neghip_header", text("datasets/neghip/neghip_64x64x64_uint8.nhdr").replace("neghip_64x64x64_uint8.raw", "in.raw").replace("64 64 64", "4 4 4") + SPLIT.decode() + neg.decode("latin-1"))
    put("nrrd_detached", "abs_datafile", nrrd_header("uint8", "1 1 1", "data file: /dev/null\n", endian=False))
    for name, h in bad.items():
        put("nrrd", name, h + "\n\1\2\3\4\5\6\7\10")
        put("nrrd_detached", name, h + "data file: in.raw\n" + SPLIT.decode() + "\1\2\3\4\5\6\7\10")
    put("nrrd_gzip", "bad_gzip_byteskip", nrrd_header("uint8", "2 2 2", "byte skip: 3\n", endian=False, encoding="gzip") + "data file: in.raw.gz\n" + SPLIT.decode() + "\0" + "x" * 11)


# ---- MetaImage ----------------------------------------------------------------------------
def metaimage_seeds():
    clean("metaimage")
    mr = raw("datasets/headmr_vtk/HeadMRVolume.raw", 48 * 62 * 20)[-64:]
    base = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = 4 4 4\nElementType = MET_UCHAR\nElementByteOrderMSB = False\n"
    put("metaimage", "headmr_mhd", (base + "ElementDataFile = in.raw\n").encode() + SPLIT + mr)
    put("metaimage", "headmr_mha", (base + "ElementDataFile = LOCAL\n").encode() + mr)
    put("metaimage", "short_mhd", (base.replace("MET_UCHAR", "MET_SHORT") + "HeaderSize = 4\nElementDataFile = in.raw\n").encode() + SPLIT + b"\0" * 4 + mr * 2)
    put("metaimage", "float_msb", (base.replace("4 4 4", "2 2 2").replace("MET_UCHAR", "MET_FLOAT").replace("False", "True") + "ElementDataFile = in.raw\n").encode() + SPLIT + struct.pack(">8f", *range(8)))
    put("metaimage", "headersize_m1", (base.replace("4 4 4", "2 2 2") + "HeaderSize = -1\nElementDataFile = in.raw\n").encode() + SPLIT + b"junk" + bytes(8))
    put("metaimage", "channels", (base.replace("4 4 4", "2 2 2") + "ElementNumberOfChannels = 2\nElementDataFile = in.raw\n").encode() + SPLIT + bytes(16))
    frog = text("datasets/frog_tissue_labels_vtk/frogtissue.mhd").replace("500 470 136", "4 4 4").replace("frogtissue.zraw", "in.raw")
    z = zlib.compress(mr)
    put("metaimage", "frog_zlib", frog.replace("260020", str(len(z))).encode() + SPLIT + z)
    put("metaimage", "frog_zlib_short", frog.encode() + SPLIT + z[:-5])
    put("metaimage", "bad_dims2", b"NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = in.raw\n" + SPLIT + bytes(4))
    put("metaimage", "bad_huge", b"NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_DOUBLE\nElementDataFile = in.raw\n" + SPLIT + bytes(4))
    put("metaimage", "bad_type", b"NDims = 3\nDimSize = 1 1 1\nElementType = MET_LONG\nElementDataFile = in.raw\n" + SPLIT + bytes(8))
    put("metaimage", "bad_nodata", b"NDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\nElementDataFile = missing.raw\n")
    put("metaimage", "list", b"NDims = 3\nDimSize = 1 1 2\nElementType = MET_UCHAR\nElementDataFile = LIST\nin.raw\nin.raw\n" + SPLIT + b"\1")


# ---- VTK legacy ---------------------------------------------------------------------------
def vtk_legacy_seeds():
    clean("vtk_legacy")
    put("vtk_legacy", "tetramesh", text("datasets/tetramesh_vtk/tetraMesh.vtk"))
    h = "# vtk DataFile Version 3.0\nfuzz seed\n"
    put("vtk_legacy", "points_ascii", h + "ASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS v float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n")
    put("vtk_legacy", "points_binary", (h + "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nASPECT_RATIO 1 1 2\nORIGIN 0 0 0\nPOINT_DATA 8\nSCALARS v unsigned_short 1\nLOOKUP_TABLE default\n").encode() + struct.pack(">8H", *range(8)) + b"\n")
    put("vtk_legacy", "sgrid", h + "ASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 2 1\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 1 1 0\nPOINT_DATA 4\nSCALARS s double 1\nLOOKUP_TABLE default\n1 2 3 4\nVECTORS vel float\n1 0 0 0 1 0 0 0 1 1 1 1\n")
    put("vtk_legacy", "rgrid", h + "ASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\nX_COORDINATES 2 float\n0 1\nY_COORDINATES 2 float\n0 2\nZ_COORDINATES 2 float\n0 3\nCELL_DATA 1\nSCALARS c int 1\nLOOKUP_TABLE default\n5\n")
    put("vtk_legacy", "ugrid", h + "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 4\nFIELD f 1\nt 1 4 float\n1 2 3 4\n")
    put("vtk_legacy", "ugrid5", "# vtk DataFile Version 5.1\nv5\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\nCELL_TYPES 1\n10\n")
    put("vtk_legacy", "polydata", h + "ASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\nLINES 1 3\n2 0 1\nVERTICES 1 2\n1 2\nPOINT_DATA 3\nNORMALS n float\n0 0 1 0 0 1 0 0 1\nTEXTURE_COORDINATES tc 2 float\n0 0 1 0 0 1\nCOLOR_SCALARS col 3\n1 0 0 0 1 0 0 0 1\n")
    put("vtk_legacy", "bad_short", h + "ASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS v float 1\nLOOKUP_TABLE default\n0 1 2\n")
    put("vtk_legacy", "bad_index", h + "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 2 float\n0 0 0 1 0 0\nCELLS 1 3\n2 0 7\nCELL_TYPES 1\n3\n")
    put("vtk_legacy", "bad_huge", h + "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 100000 100000 100000\nPOINT_DATA 1000000000000000\nSCALARS v double 1\nLOOKUP_TABLE default\n")
    put("vtk_legacy", "bad_huge_points", h + "BINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4000000000 double\n")
    put("vtk_legacy", "office_cut", raw("datasets/office_flow/office.binary.vtk", 4096))
    put("vtk_legacy", "not_vtk", "hello\n")


# ---- VTK XML ------------------------------------------------------------------------------
def vtk_xml_seeds():
    clean("vtk_xml")
    hdr = '<?xml version="1.0"?>\n<VTKFile type="{t}" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
    put("vtk_xml", "image_ascii", hdr.format(t="ImageData") + '<ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 1 0 1 0 1">\n<PointData Scalars="v">\n<DataArray type="Float32" Name="v" format="ascii">0 1 2 3 4 5 6 7</DataArray>\n</PointData>\n<CellData/>\n</Piece>\n</ImageData>\n</VTKFile>\n')
    b64 = __import__("base64")
    payload = struct.pack("<Q", 8) + bytes(range(8))
    put("vtk_xml", "image_binary", hdr.format(t="ImageData") + '<ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 1 0 1 0 1">\n<PointData Scalars="v">\n<DataArray type="UInt8" Name="v" format="binary">' + b64.b64encode(payload).decode() + '</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n')
    app = struct.pack("<Q", 16) + struct.pack("<8H", *range(8))
    put("vtk_xml", "image_appended", (hdr.format(t="ImageData") + '<ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 1 0 1 0 1">\n<PointData Scalars="v">\n<DataArray type="UInt16" Name="v" format="appended" offset="0"/>\n</PointData>\n</Piece>\n</ImageData>\n<AppendedData encoding="raw">\n_').encode() + app + b"\n</AppendedData>\n</VTKFile>\n")
    zc = zlib.compress(struct.pack("<8f", *range(8)))
    zhead = struct.pack("<QQQQ", 1, 32, 32, len(zc))
    put("vtk_xml", "image_zlib", (hdr.format(t="ImageData").replace('header_type="UInt64"', 'header_type="UInt64" compressor="vtkZLibDataCompressor"') + '<ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 1 0 1 0 1">\n<PointData>\n<DataArray type="Float32" Name="v" format="appended" offset="0"/>\n</PointData>\n</Piece>\n</ImageData>\n<AppendedData encoding="raw">\n_').encode() + zhead + zc + b"\n</AppendedData>\n</VTKFile>\n")
    put("vtk_xml", "ugrid", hdr.format(t="UnstructuredGrid") + '<UnstructuredGrid>\n<Piece NumberOfPoints="4" NumberOfCells="1">\n<Points>\n<DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray>\n</Points>\n<Cells>\n<DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray>\n</Cells>\n<PointData>\n<DataArray type="Float32" Name="t" format="ascii">1 2 3 4</DataArray>\n</PointData>\n<CellData>\n<DataArray type="Float32" Name="c" NumberOfComponents="2" format="ascii">1 2</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n')
    put("vtk_xml", "sgrid", hdr.format(t="StructuredGrid") + '<StructuredGrid WholeExtent="0 1 0 1 0 0">\n<Piece Extent="0 1 0 1 0 0">\n<Points>\n<DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 1 1 0</DataArray>\n</Points>\n<PointData>\n<DataArray type="Float32" Name="s" format="ascii">1 2 3 4</DataArray>\n</PointData>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n')
    put("vtk_xml", "rgrid", hdr.format(t="RectilinearGrid") + '<RectilinearGrid WholeExtent="0 1 0 1 0 1">\n<Piece Extent="0 1 0 1 0 1">\n<Coordinates>\n<DataArray type="Float32" format="ascii">0 1</DataArray>\n<DataArray type="Float32" format="ascii">0 1</DataArray>\n<DataArray type="Float32" format="ascii">0 1</DataArray>\n</Coordinates>\n</Piece>\n</RectilinearGrid>\n</VTKFile>\n')
    put("vtk_xml", "polydata", hdr.format(t="PolyData") + '<PolyData>\n<Piece NumberOfPoints="3" NumberOfPolys="1">\n<Points>\n<DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0</DataArray>\n</Points>\n<Polys>\n<DataArray type="Int32" Name="connectivity" format="ascii">0 1 2</DataArray>\n<DataArray type="Int32" Name="offsets" format="ascii">3</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n')
    put("vtk_xml", "bad_huge", hdr.format(t="ImageData") + '<ImageData WholeExtent="0 100000 0 100000 0 100000" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 100000 0 100000 0 100000">\n<PointData>\n<DataArray type="Float64" Name="v" format="ascii">0</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n')
    put("vtk_xml", "bad_huge_points", hdr.format(t="UnstructuredGrid") + '<UnstructuredGrid>\n<Piece NumberOfPoints="4000000000" NumberOfCells="0">\n<Points>\n<DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0</DataArray>\n</Points>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n')
    put("vtk_xml", "not_xml", "<VTKFile")


# ---- PLOT3D -------------------------------------------------------------------------------
def plot3d_seeds():
    clean("plot3d")
    ni, nj, nk = 2, 2, 2
    n = ni * nj * nk
    xyz = struct.pack(">3i", ni, nj, nk) + struct.pack(">%df" % (3 * n), *[float(i % 2 + (i // 2) % 2 + i // 4) for i in range(3 * n)])
    q = struct.pack(">3i", ni, nj, nk) + struct.pack(">4f", 0.5, 0.0, 1e6, 0.0) + struct.pack(">%df" % (5 * n), *[1.0 + 0.1 * i for i in range(5 * n)])
    put("plot3d", "tiny", xyz + SPLIT + q)
    put("plot3d", "tiny_geometry", xyz)
    put("plot3d", "tiny_shortq", xyz + SPLIT + q[:40])
    bx = raw("datasets/bluntfin_plot3d/bluntfinxyz.bin", 12)
    put("plot3d", "bluntfin_header", bx + struct.pack(">16f", *range(16)))
    put("plot3d", "bad_huge", struct.pack(">3i", 100000, 100000, 100000) + bytes(16))
    put("plot3d", "bad_negative", struct.pack(">3i", -1, 2, 2) + bytes(16))


def exodus_seeds():
    clean("exodus")
    put("exodus", "disk_out_ref_cut", raw("datasets/disk_out_ref/disk_out_ref.ex2", MAX_SEED))
    put("exodus", "cdf_magic", b"CDF\x01" + bytes(28))
    put("exodus", "hdf5_magic", b"\x89HDF\r\n\x1a\n" + bytes(64))


# ---- CSV ----------------------------------------------------------------------------------
def csv_seeds():
    clean("csv")
    for path, rows in (("datasets/cars/cars_statlib_406.csv", 40), ("datasets/cars/cars_vtkdata.csv", 20),
                       ("datasets/cars/vehicle_data_vtkdata.csv", 20), ("datasets/flights_200k/flights_200k.csv", 40)):
        with open(os.path.join(ROOT, path), "rb") as f:
            lines = f.read(200000).split(b"\n")[:rows]
        put("csv", os.path.basename(path)[:-4], b"\n".join(lines) + b"\n")
    put("csv", "quoted", 'name,"x, y",z\n"a ""q"" b",1,2\n"multi\nline",3,4\n')
    put("csv", "bom_crlf", "\ufeffa,b\r\n1,2\r\n3,4\r\n")
    put("csv", "empty_fields", "a,b,c\n1,,x\n2,3,\n,,\n")
    put("csv", "numbers", "a,b\n1e308,-1e-320\n+5,0x10\n1e999,nan\ninf,-0\n")
    put("csv", "bad_ragged", "a,b\n1,2,3\n")
    put("csv", "bad_quote", 'a,b\n"never closed,1\n')
    put("csv", "bad_after_quote", 'a,b\n"x"y,1\n')
    put("csv", "bad_dup", "a,a\n1,2\n")
    put("csv", "bad_noname", "a,,c\n1,2,3\n")
    put("csv", "blank_lines", "a\n1\n\n2\n\n")


# ---- JSON documents -------------------------------------------------------------------------
def dumps(doc):
    return json.dumps(doc, indent=1)


def scene_seeds():
    clean("scene")
    # the scene target binds tiny data sets only (fuzz/targets/scene.cpp): the seeds' data sets are swapped for tiny ones
    small = {"flights-200k": "table:rows=300,dims=4", "frog-labels": "phantom-labels:size=16", "disk-out-ref-tet": "tetramesh",
             "disk-out-ref": "tetramesh", "disk-out-ref-hex": "tetramesh", "neghip": "gaussian-blob:size=16", "tooth": "marschner-lobb:size=16",
             "headsq": "ramp:size=16", "headmr": "phantom-spheres:size=16", "mri-t1": "phantom-spheres:size=16",
             "mri-t1-labels": "phantom-labels:size=16", "bluntfin": "gaussian-blob:size=12", "office": "tetramesh",
             "basins": "basins:size=16,iterations=8", "phantom-spheres": "phantom-spheres:size=16"}
    for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "*", "*.json"))):
        tech = os.path.basename(os.path.dirname(path))
        if path.endswith(".model.json") or "brush" in os.path.basename(path) and "technique" not in text(path):
            continue
        doc = json.loads(text(path))
        if not isinstance(doc, dict) or "technique" not in doc:
            continue
        if isinstance(doc.get("dataset"), str):
            ds = doc["dataset"]
            base = ds.split(":")[0]
            if base in small:
                doc["dataset"] = small[base]
            elif base == "table":
                doc["dataset"] = "table:rows=500" + ("," + ",".join(p for p in ds.split(":", 1)[1].split(",") if not p.startswith("rows=")) if ":" in ds else "")
                doc["dataset"] = doc["dataset"].rstrip(",")
        labels = doc.get("labels")
        if isinstance(labels, dict) and isinstance(labels.get("dataset"), str) and labels["dataset"].split(":")[0] in small:
            labels["dataset"] = small[labels["dataset"].split(":")[0]]
        if tech == "rbf" and "model" not in doc:  # an encoding scene: a tiny volume, its default attribute
            doc["dataset"] = "gaussian-blob:size=10"
            doc.pop("attribute", None)
            doc["max_rbfs"] = 2
        if "image" in doc:
            doc["image"] = [32, 24] if tech == "rbf" else [160, 120] if tech == "sdof" else [200, 120]
        if tech == "sdof" and isinstance(doc.get("size"), list):  # shapes of at most 64 px (scene.cpp)
            doc["size"] = [min(v, 64) for v in doc["size"]]
        if tech == "sdof" and doc.get("application") == "files":  # 36 files in 160x120
            doc["row_height"] = 8
        if isinstance(doc.get("dataset"), str) and doc["dataset"].startswith("flow:"):  # at most 2000 cells (scene.cpp)
            doc["dataset"] = re.sub(r"cells=[0-9]+", "cells=800", doc["dataset"])
        if tech == "flowfc" and isinstance(doc.get("grid"), int):
            doc["grid"] = min(doc["grid"], 12 if doc.get("mode") == "render" else 16)
        if tech == "flowfc" and isinstance(doc.get("streamlines"), dict):  # part 2's line limits (scene.cpp)
            lines = doc["streamlines"]
            if doc.get("mode") == "trace":
                lines["lattice"] = min(lines.get("lattice", 2), 2)
            else:
                lines["max_lines"] = min(lines.get("max_lines", 8), 4 if doc.get("mode") == "render" else 8)
            if "max_length" in lines:
                lines["max_length"] = min(lines["max_length"], 2)
        procedural = doc.get("process", {}).get("procedural") if isinstance(doc.get("process"), dict) else None
        if isinstance(procedural, dict):  # at most 64 sensors (scene.cpp)
            procedural["sensors"] = min(procedural.get("sensors", 16), 48)
            for ev in procedural.get("events", []):
                if isinstance(ev.get("sensor"), int):
                    ev["sensor"] = min(ev["sensor"], 47)
        # the files a scene names are copied flat into the target's scratch folder (scene.cpp copy_bundled)
        for key in ("brushes", "listing", "geojson"):
            if isinstance(doc.get(key), str):
                doc[key] = os.path.basename(doc[key])
        if doc.get("twolevel") == "../twolevel/basins.json":
            doc["twolevel"] = "twolevel_basins.json"
        put("scene", tech + "_" + os.path.basename(path)[:-5], dumps(doc))
    put("scene", "minimal_twolevel", dumps({"technique": "twolevel", "dataset": "gaussian-blob:size=16", "image": [16, 16]}))
    put("scene", "minimal_contour", dumps({"technique": "contour", "dataset": "ramp:size=8", "camera": {"azimuth": 10, "projection": "perspective", "fov": 30}}))
    put("scene", "minimal_parcoords", dumps({"technique": "parcoords", "dataset": "table:rows=50,dims=3,nan=0.1,text=1", "mode": "brush",
                                              "brushes": {"brushes": [{"type": "range", "axis": "x0", "range": [0.2, 0.6]}]}}))
    put("scene", "labels_path", dumps({"technique": "twolevel", "dataset": {"path": "in.nrrd"}, "labels": {"dataset": "phantom-labels:size=8"}}))
    put("scene", "minimal_flowfc_brush", dumps({"technique": "flowfc", "mode": "brush", "dataset": "flow:cells=200,field=saddle,cell=hex",
                                                 "derived": ["vorticity(velocity)"], "brushes": {"brushes": [
                                                     {"name": "l", "type": "lasso", "axes": ["pressure", "|velocity|"], "polygon": [[0, 0], [1, 0.2], [0.5, 1]]},
                                                     {"name": "r", "type": "range", "axis": "pressure", "range": [0.2, 0.6], "smooth": 10},
                                                     {"type": "or", "of": ["l", "r"]}]}}))
    # part 2's modes with every mapping type and the render settings (scene.cpp renders them)
    put("scene", "minimal_flowfc_render", dumps({"technique": "flowfc", "mode": "render", "dataset": "flow:cells=300,field=saddle,cell=hex", "grid": 12,
                                                  "image": [32, 24], "brushes": {"brushes": [{"name": "p", "type": "range", "axis": "pressure", "range": [0.3, 0.7]}]},
                                                  "streamlines": {"separation": 0.3, "max_lines": 4, "width": 2, "step": 0.05, "tolerance": 1e-5},
                                                  "render": {"ambient": 0.2, "diffuse": 0.6, "specular": 0.3, "shininess": 12, "global": "mip"},
                                                  "mappings": [{"type": "quintuplet", "attribute": "pressure", "mode": "intermediate-reference", "spacing": "proportional",
                                                                "reference": 0.5, "difference": 0.2, "alpha_reference": 0.5},
                                                               {"type": "doi-volume", "doi": "p", "hue": 40, "max_opacity": 0.1},
                                                               {"type": "iso", "attribute": "temperature", "value": 0.4, "colour": [0.2, 0.6, 0.9]},
                                                               {"type": "streamlines", "colour": "illuminated"}]}))
    put("scene", "minimal_flowfc_trace_seeds", dumps({"technique": "flowfc", "mode": "trace", "dataset": "flow:cells=300,field=rotation", "grid": 10,
                                                       "streamlines": {"seeds": [[0.5, 0.5, 0.5], [1.0, 0.3, 0.7]], "max_length": 2, "min_speed": 0.01}}))
    put("scene", "minimal_processvis", dumps({"technique": "processvis", "mode": "layout", "dataset": "plant:tanks=2,pumps=1",
                                               "process": {"procedural": {"sensors": 6, "group_size": 3, "duration": 20}}, "frames": 3,
                                               "rotate_deg_per_frame": 10, "lod": {"lens": {"x": 10, "y": 10, "radius": 30}}}))
    put("scene", "processvis_inline_bad", dumps({"technique": "processvis", "dataset": "plant", "process": {"description": "nope.json", "stream": "plant_stream.csv"}}))
    put("scene", "minimal_sdof_shapes", dumps({"technique": "sdof", "dataset": "shapes", "application": "shapes", "image": [48, 32]}))
    put("scene", "sdof_chess_bad_fen", dumps({"technique": "sdof", "dataset": "chess", "application": "chess", "image": [32, 32],
                                               "fen": "8/8/8/8/8/8/8/8 w - - 0 1", "square": "e3", "relation": "covering"}))
    put("scene", "bad_technique", dumps({"technique": "nope", "dataset": "neghip"}))
    put("scene", "bad_json", '{"technique": "twolevel", "dataset": "neghip", "image": [1e400, 2]}')
    put("scene", "bad_image", dumps({"technique": "twolevel", "dataset": "neghip", "image": [0, 99999]}))


def rbf_model_seeds():
    clean("rbf_model")
    for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "rbf", "*.model.json"))):
        put("rbf_model", os.path.basename(path)[:-5], text(path))
    tiny = {"basis": "gaussian", "bias": 0.5, "centers": [[0, 0, 0], [1, 2, 3]], "widths": [1, 0.5], "weights": [2, -1]}
    put("rbf_model", "tiny", dumps(tiny))
    put("rbf_model", "tiny_imq", dumps(dict(tiny, basis="imq", input={"name": "x", "points": 10, "bounds": [[0, 0, 0], [1, 1, 1]], "range": [0, 1]},
                                             error={"rms_rel": 0.1, "max_rel": 0.2, "mean_rel": 0.05}, encoder={"name": "greedy"})))
    put("rbf_model", "bad_width", dumps(dict(tiny, widths=[0, -1])))
    put("rbf_model", "bad_lengths", dumps(dict(tiny, weights=[1])))
    put("rbf_model", "bad_basis", dumps(dict(tiny, basis="cubic")))
    put("rbf_model", "bad_number", '{"basis": "gaussian", "bias": 1e400, "centers": [], "widths": [], "weights": []}')


def brush_seeds():
    clean("brush")
    for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "parcoords", "*brush*.json"))):
        doc = json.loads(text(path))
        if "brushes" in doc and isinstance(doc["brushes"], list):
            put("brush", os.path.basename(path)[:-5], dumps(doc))
    put("brush", "angular_and_not", dumps({"brushes": [
        {"name": "a", "type": "angular", "axes": ["x0", "x1"], "angles": [-60, 10], "smooth": 20},
        {"name": "r", "type": "range", "axis": "x3", "range": [0, 3]},
        {"name": "n", "type": "not", "of": ["r"]},
        {"type": "and", "norm": "minmax", "of": ["a", {"type": "or", "norm": "lukasiewicz", "of": ["n", "r"]}]}], "doi": "a"}))
    put("brush", "view_axes", dumps({"axes": ["a", {"column": "b", "flip": True, "scale": 0.5, "pan": 0.1, "range": [0, 10]}, "x2", "c"],
                                     "mapping": "common-zero", "brushes": [{"type": "angular", "axes": ["a", "b"], "angles": [-89, 89]}]}))
    put("brush", "common_range", dumps({"mapping": "common-range", "axes": ["x0", "x1", "x3"], "brushes": [{"type": "range", "axis": "x3", "range": [-1e308, 1e308], "smooth": 100}]}))
    put("brush", "bad_cycle", dumps({"brushes": [{"name": "p", "type": "and", "of": ["q"]}, {"name": "q", "type": "or", "of": ["p"]}]}))
    put("brush", "bad_text_axis", dumps({"brushes": [{"type": "range", "axis": "Name", "range": [0, 1]}]}))
    put("brush", "bad_not_adjacent", dumps({"brushes": [{"type": "angular", "axes": ["a", "c"], "angles": [0, 10]}]}))
    put("brush", "bad_angles", dumps({"brushes": [{"type": "angular", "axes": ["a", "b"], "angles": [90, -90]}]}))
    put("brush", "lasso_or_range", dumps({"brushes": [
        {"name": "l", "type": "lasso", "axes": ["x0", "x1"], "polygon": [[0, 0], [1, 0.2], [0.5, 1], [0.2, 0.6]], "smooth": 20},
        {"name": "r", "type": "range", "axis": "a", "range": [2, 5], "smooth": 10},
        {"type": "or", "norm": "minmax", "of": ["l", "r"]}]}))
    put("brush", "bad_lasso_two_vertices", dumps({"brushes": [{"type": "lasso", "axes": ["a", "b"], "polygon": [[0, 0], [1, 1]]}]}))
    put("brush", "bad_lasso_flat", dumps({"brushes": [{"type": "lasso", "axes": ["a", "b"], "polygon": [[0, 1], [1, 1], [2, 1]]}]}))


def suite_seeds():
    clean("suite")
    for path in sorted(glob.glob(os.path.join(ROOT, "bench", "suites", "*.json"))):
        doc = json.loads(text(path))
        cases = []
        for c in doc.get("cases", [])[:12]:
            if isinstance(c.get("scene"), str):
                sp = os.path.normpath(os.path.join(os.path.dirname(path), c["scene"]))
                if not os.path.exists(sp):
                    continue
                c = dict(c, scene=json.loads(text(sp)))
            cases.append(c)
        doc["cases"] = cases
        data = dumps(doc)
        while len(data.encode()) > MAX_SEED and len(doc["cases"]) > 1:
            doc["cases"] = doc["cases"][:-1]
            data = dumps(doc)
        put("suite", os.path.basename(path)[:-5], data)
    put("suite", "tiny_sweep", dumps({"name": "t", "repeat": 1, "cases": [{"name": "s", "scene": {"technique": "twolevel", "dataset": "gaussian-blob:size=8"},
                                       "variants": ["reference"], "sweep": {"field": "camera.azimuth", "from": 0, "to": 90, "step": 45},
                                       "override": {"image": [8, 8], "camera.zoom": 2}, "threads": [1, 0]}]}))
    put("suite", "values_sweep", dumps({"name": "g", "kind": "growth", "cases": [{"name": "g", "scene": {"technique": "parcoords", "dataset": "table:rows=10"},
                                         "sweep": {"field": "dataset", "values": [1, 2]}, "budget": {"psnr_db_min": 30}}]}))
    put("suite", "bad_sweep", dumps({"name": "b", "cases": [{"name": "s", "scene": {"technique": "twolevel", "dataset": "neghip"}, "sweep": {"field": "camera.azimuth", "from": 0, "to": 1e9, "step": 1e-9}}]}))


def results_seeds():
    clean("results")
    fx = json.loads(text("tests/harness/fixtures/results_fixture.json"))
    put("results", "fixture", dumps(fx))
    for path in sorted(glob.glob(os.path.join(ROOT, "reports", "*", "results.json"))):
        doc = json.loads(text(path))
        recs = doc.get("records", [])
        doc["records"] = recs[:6]
        data = json.dumps(doc)
        while len(data.encode()) > MAX_SEED and len(doc["records"]) > 1:
            doc["records"] = doc["records"][:-1]
            data = json.dumps(doc)
        put("results", os.path.basename(os.path.dirname(path)), data)
    if fx.get("records"):
        r = dict(fx["records"][0])
        put("results", "failed_record", dumps(dict(fx, records=[{"case": r.get("case"), "variant": "x", "failed": True, "message": "boom"}, r])))
        put("results", "bad_time", dumps(dict(fx, records=[dict(r, time_ms={"median": "slow"})])))
    put("results", "bad_top", '{"records": 3}')


# ---- sdof's formats: FEN, the file listing, GeoJSON -----------------------------------------
def fen_seeds():
    clean("fen")
    good = {"start": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1",
            "knight_e3": "4r1k1/q7/1b6/3n4/5p2/4N3/3P1PPP/2Q1R1K1 w - - 0 1",
            "pins": "4k3/8/8/8/R3r3/8/4B3/4K3 b - - 3 40",
            "en_passant_b": "r3k2r/pppp1ppp/8/8/4pP2/8/PPPPP1PP/R3K2R b Kq f3 0 12",
            "en_passant_w": "4k3/8/8/3pP3/8/8/8/4K3 w - d6 0 2",
            "split_digits": "4k3/44/11111111/8/8/8/8/K7 w - - 100000 99999",
            "tabs": " 4k3/8/8/8/8/8/8/K7\tb\t-\t-\t0\t1\n"}
    for name, fen in good.items():
        put("fen", name, fen)
    # the bad inputs of tests/sdof/chess_test.cpp
    bad = {"bad_fields": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq -",
           "bad_nine": "rnbqkbnr/pppppppp/9/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1",
           "bad_seven_ranks": "rnbqkbnr/pppppppp/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1",
           "bad_letter": "rnbqkbnr/ppppxppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1",
           "bad_no_king": "rnbq1bnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1",
           "bad_castling": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w QK - 0 1",
           "bad_en_passant": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq e3 0 1",
           "bad_halfmove": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - -1 1",
           "bad_fullmove": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 0",
           "bad_big_clock": "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 99999999999999999999 1"}
    for name, fen in bad.items():
        put("fen", name, fen)


def listing_seeds():
    clean("listing")
    put("listing", "listing", text("scenes/sdof/listing.csv"))
    put("listing", "typed", "name,size,modified,type\ndocs/,0,2026-12-10,directory\na.png,12,2026-12-10T08:59:59.5+01:00,image\n"
                            "b.tar.gz,1e9,1970-01-01T00:00:00Z,\nc.cpp,3,2024-02-29,code\n\"q,\"\"x\"\"\",5,2026-12-10T23:59:60-12:00,other\n")
    put("listing", "offsets", "name,size,modified\nx,1,2024-05-01T14:03Z\ny,2,2024-05-01T14:03:27.123456789-00:30\nz,3,0001-01-01\nw,4,9999-12-31T23:59:59+14:00\n")
    put("listing", "one_row", "modified,size,name\n2024-05-01,1,only\n")
    # the bad inputs of tests/sdof/applications_test.cpp
    put("listing", "bad_no_date", "name,size,modified\na,1,2024-05-02\nb,2,\n")
    put("listing", "bad_date", "name,size,modified\na,1,2024-05-02\nb,2,yesterday\n")
    put("listing", "bad_size_column", "name,bytes,modified\na,1,2024-05-02\n")
    put("listing", "bad_numeric_dates", "name,size,modified\na,1,20240502\n")
    put("listing", "bad_no_rows", "name,size,modified\n")
    put("listing", "bad_month", "name,size,modified\na,1,2024-13-02T25:61:00+99:99\n")


def geojson_seeds():
    clean("geojson")
    town = json.loads(text("scenes/sdof/map.geojson"))
    feats = town["features"]
    by_layer = {}
    for f in feats:  # the first two features of each layer
        by_layer.setdefault(f["properties"]["layer"], []).append(f)
    small = [f for fs in by_layer.values() for f in fs[:2]]
    put("geojson", "town_small", dumps(dict(town, features=small)))
    road = {"type": "Feature", "properties": {"layer": "roads"}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [10, 5], [20, 0]]}}
    poly = {"type": "Feature", "properties": {"layer": "parks"}, "geometry": {"type": "Polygon", "coordinates": [
        [[0, 0], [8, 0], [8, 8], [0, 8], [0, 0]], [[2, 2], [4, 2], [4, 4], [2, 2]]]}}
    multi = {"type": "Feature", "properties": {"layer": "water"}, "geometry": {"type": "GeometryCollection", "geometries": [
        {"type": "MultiPoint", "coordinates": [[1, 1], [2, 3]]}, {"type": "MultiLineString", "coordinates": [[[0, 1], [1, 0]]]},
        {"type": "MultiPolygon", "coordinates": [[[[5, 5], [6, 5], [6, 6], [5, 5]]]]}, {"type": "Point", "coordinates": [3, 3, 7]}]}}
    put("geojson", "shapes", dumps({"type": "FeatureCollection", "features": [road, poly, multi]}))
    put("geojson", "one_point", dumps({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"layer": "pois"},
                                                                                "geometry": {"type": "Point", "coordinates": [1e300, -1e300]}}]}))
    put("geojson", "far_apart", dumps({"type": "FeatureCollection", "features": [dict(road, geometry={"type": "LineString", "coordinates": [[-1e308, 0], [1e308, 1]]})]}))
    # the bad inputs of tests/sdof/applications_test.cpp
    put("geojson", "bad_parse", '{"type": "FeatureCollection", "features": [\n{"type": "Feature",, }]}')
    put("geojson", "bad_no_geometry", dumps({"type": "FeatureCollection", "features": [road, {"type": "Feature", "properties": {"layer": "x"}}]}))
    put("geojson", "bad_coords", dumps({"type": "FeatureCollection", "features": [road, dict(road, geometry={"type": "LineString", "coordinates": [[0, "a"], [1]]})]}))
    put("geojson", "bad_empty", dumps({"type": "FeatureCollection", "features": []}))
    put("geojson", "bad_layer", dumps({"type": "FeatureCollection", "features": [dict(road, properties={"layer": 3})]}))
    put("geojson", "bad_type", dumps({"type": "FeatureCollection", "features": [dict(road, geometry={"type": "Curve", "coordinates": []})]}))


# ---- processvis's formats: the process description and stream ----------------------------------
PROCESS_DESCRIPTION = {"sensors": [
    {"id": "T1", "unit": "C", "range": [10, 90], "scale": [0, 100], "anchor": "tank0"},
    {"id": "T2", "column": "temp2", "range": [10, 90], "anchor": [0, 0, 1]},
    {"id": "P1", "range": [1, 5], "anchor": "pump0"}],
    "groups": [{"id": "temps", "sensors": ["T1", "T2"], "lod": [
        {"id": "led", "instrument": "led"},
        {"id": "all", "instrument": "multigauge", "history": 4, "coarser": "avg"},
        {"id": "avg", "instrument": "numeric", "size": [80, 30], "coarser": "led"}]}]}


def process_description_seeds():
    clean("process_description")
    put("process_description", "plant", text("scenes/processvis/plant_process.json"))
    put("process_description", "tests", dumps(PROCESS_DESCRIPTION))
    levels = [{"id": "t", "instrument": "text", "intervals": [{"from": 0, "to": 1, "label": "low"}, {"from": 1, "to": 1e308, "label": "high"}],
               "coarser": "i", "min_doi": 0.9, "caption": "x"},
              {"id": "i", "instrument": "icon", "intervals": [{"from": -1, "to": 0, "label": "off"}], "coarser": "n", "min_doi": -1},
              {"id": "n", "instrument": "numeric", "base": "hex", "digits": 6, "coarser": "tr"},
              {"id": "tr", "instrument": "trace", "trace_seconds": 1e-6, "sensors": ["a"], "coarser": "b"},
              {"id": "b", "instrument": "bars", "size": [1e-300, 1e300]}]
    put("process_description", "instruments", dumps({"time_column": "t", "sensors": [
        {"id": "a", "range": [0, 0], "anchor": "column0"}, {"id": "b", "range": [-1e308, 1e308], "scale": [-1, 1], "anchor": "pipe3"}],
        "groups": [{"id": "g", "caption": "G", "sensors": ["a", "b"], "lod": levels}, {"id": "h", "sensors": ["b"]}]}))
    d = json.dumps(PROCESS_DESCRIPTION)
    # the bad inputs of tests/processvis/process_test.cpp
    put("process_description", "bad_range", d.replace("[1, 5]", "[5, 1]"))
    put("process_description", "bad_cycle", d.replace('{"id": "led", "instrument": "led"}', '{"id": "led", "instrument": "led", "coarser": "all"}'))
    put("process_description", "bad_group_sensor", d.replace('["T1", "T2"]', '["T1", "T7"]'))
    put("process_description", "bad_link", d.replace('"coarser": "led"', '"coarser": "lde"'))
    put("process_description", "bad_part", d.replace('"pump0"', '"pump99"'))
    put("process_description", "bad_no_anchor", d.replace(', "anchor": [0, 0, 1]', ''))
    put("process_description", "bad_duplicate", d.replace('"id": "P1"', '"id": "T1"'))


def process_stream_seeds():
    clean("process_stream")
    put("process_stream", "plant", text("scenes/processvis/plant_stream.csv"))
    header = "time,L0,T0,L1,T1,T1b,P0,flow_feed,flow_reflux,S0,C0,N0\n"
    put("process_stream", "one_sample", header + "0,50,53,73,50,48,3.5,15,9.5,1,80,0\n")
    put("process_stream", "reordered", "N0,C0,S0,flow_reflux,flow_feed,P0,T1b,T1,L1,T0,L0,time,extra\n" + "0,1,2,3,4,5,6,7,8,9,10,-1e308,x\n" * 2)
    put("process_stream", "holds", header + "0,1,1,1,1,1,1,1,1,1,1,1\n0,2,2,2,2,2,2,2,2,2,2,2\n1e308,3,3,3,3,3,3,3,3,3,3,3\n")
    # the bad inputs of tests/processvis/process_test.cpp
    put("process_stream", "bad_no_column", "time,L0,T0\n0,1,2\n")
    put("process_stream", "bad_backwards", header + "0,1,1,1,1,1,1,1,1,1,1,1\n5,1,1,1,1,1,1,1,1,1,1,1\n4,1,1,1,1,1,1,1,1,1,1,1\n")
    put("process_stream", "bad_value", header + "0,1,1,1,1,1,1,1,1,1,1,1\n1,1,hot,1,1,1,1,1,1,1,1,1\n")
    put("process_stream", "bad_empty", header)
    put("process_stream", "bad_nan_time", header + "nan,1,1,1,1,1,1,1,1,1,1,1\n")


# ---- dictionaries (fuzz/dict/<format>.dict) ---------------------------------------------------
JSON_TOKENS = ['"{"', '"}"', '"["', '"]"', '":"', '","', '"true"', '"false"', '"null"', '"-"', '"0"', '"1e400"', '"-1"',
               '"1.5"', '"\\\\u0000"', '"\\""', '"\\\\"', '"1e-400"', '"9223372036854775808"', '"-0"', '"NaN"']


def literals(patterns, exclude=()):
    words = set()
    for pat in patterns:
        for path in glob.glob(os.path.join(ROOT, pat)):
            if any(e in path for e in exclude):
                continue
            for m in re.finditer(r'"([A-Za-z_][A-Za-z0-9_ .@-]{0,30})"', text(path)):
                w = m.group(1)
                if "  " not in w and not w.endswith(" ") and (len(w) < 20 or "_" in w):
                    words.add(w)
    return sorted(words)


def write_dict(name, entries):
    d = os.path.join(ROOT, "fuzz", "dict")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name + ".dict"), "w") as f:
        f.write("# libFuzzer dictionary, written by fuzz/make_seeds.py\n")
        for e in entries:
            f.write(e + "\n")


def q(w):  # entries are written in libFuzzer's escaped form already (\\xAB, \\", \\\\)
    return '"' + w + '"'


def qj(w):  # a JSON string token: "\"name\""
    return '"\\"' + w.replace("\\", "\\\\").replace('"', '\\"') + '\\""'


def dicts():
    nrrd = ["NRRD0004", "NRRD0005", "NRRD0001", ": ", ":=", "\\x0a", "\\x0a\\x0a", "#", "type", "dimension", "sizes", "spacings",
            "space directions", "space origin", "endian", "encoding", "data file", "datafile", "line skip", "lineskip",
            "byte skip", "byteskip", "little", "big", "raw", "gzip", "gz", "(1,0,0)", "(0,1,0)", "(0,0,1)", "none", "LIST", "%03d",
            "in.raw", "in.raw.gz", "/dev/null", "/dev/zero", "-1", "2147483647", "4294967296", "nan", "inf", "1e308",
            "content", "kinds", "space", "space dimension", "units", "labels", "centers", "thicknesses", "axis mins", "axis maxs",
            "min", "max", "old min", "old max", "measurement frame", "block size", "number", "--fcv-fuzz-next-file--"]
    nrrd += ["signed char", "int8", "uchar", "unsigned char", "uint8", "short", "ushort", "uint16", "int16", "int", "uint",
             "int32", "uint32", "float", "double", "long long", "int64", "block"]
    write_dict("nrrd", [q(w) for w in nrrd])
    meta = ["ObjectType", "Image", "NDims", "DimSize", "ElementSize", "ElementSpacing", "ElementType", "ElementDataFile",
            "ElementByteOrderMSB", "BinaryDataByteOrderMSB", "BinaryData", "CompressedData", "CompressedDataSize", "HeaderSize",
            "ElementNumberOfChannels", "TransformMatrix", "Offset", "CenterOfRotation", "AnatomicalOrientation", "ElementMin", "ElementMax",
            "MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT", "MET_UINT", "MET_INT", "MET_FLOAT", "MET_DOUBLE", "MET_LONG",
            "MET_ULONG_LONG", "LOCAL", "LIST", "in.raw", "True", "False", " = ", "-1", "%d", "--fcv-fuzz-next-file--"]
    write_dict("metaimage", [q(w) for w in meta])
    legacy = ["# vtk DataFile Version 2.0", "# vtk DataFile Version 5.1", "ASCII", "BINARY", "DATASET", "STRUCTURED_POINTS",
              "STRUCTURED_GRID", "RECTILINEAR_GRID", "UNSTRUCTURED_GRID", "POLYDATA", "FIELD", "DIMENSIONS", "ORIGIN", "SPACING",
              "ASPECT_RATIO", "POINTS", "X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES", "CELLS", "CELL_TYPES", "OFFSETS",
              "CONNECTIVITY", "VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS", "POINT_DATA", "CELL_DATA", "SCALARS", "VECTORS",
              "NORMALS", "TENSORS", "TENSORS6", "TEXTURE_COORDINATES", "COLOR_SCALARS", "LOOKUP_TABLE", "default", "METADATA",
              "INFORMATION", "NAME", "DATA", "COMPONENT_NAMES", "float", "double", "int", "unsigned_int", "short", "unsigned_short",
              "char", "unsigned_char", "long", "unsigned_long", "vtkIdType", "vtktypeint64", "vtktypeint32", "bit", "string",
              "utf8_string", "variant", "GLOBAL_IDS", "PEDIGREE_IDS", "EDGE_FLAGS", "nan", "-1", "4294967296", "\\x0a"]
    write_dict("vtk_legacy", [q(w) for w in legacy])
    xml = ["<?xml version=\\\"1.0\\\"?>", "<VTKFile", "</VTKFile>", "type=", "version=", "byte_order=", "LittleEndian", "BigEndian",
           "header_type=", "UInt32", "UInt64", "compressor=", "vtkZLibDataCompressor", "vtkLZ4DataCompressor", "vtkLZMADataCompressor",
           "ImageData", "StructuredGrid", "RectilinearGrid", "UnstructuredGrid", "PolyData", "PImageData", "vtkMultiBlockDataSet",
           "WholeExtent=", "Extent=", "Origin=", "Spacing=", "Direction=", "<Piece", "</Piece>", "NumberOfPoints=", "NumberOfCells=",
           "NumberOfVerts=", "NumberOfLines=", "NumberOfStrips=", "NumberOfPolys=", "<PointData", "</PointData>", "<CellData",
           "</CellData>", "<FieldData", "<Points>", "</Points>", "<Cells>", "</Cells>", "<Verts>", "<Lines>", "<Polys>",
           "<Coordinates>", "</Coordinates>", "<DataArray", "</DataArray>", "Name=", "NumberOfComponents=", "NumberOfTuples=",
           "format=", "ascii", "binary", "appended", "offset=", "<AppendedData", "</AppendedData>", "encoding=", "raw", "base64",
           "Scalars=", "Vectors=", "connectivity", "offsets", "types", "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16",
           "Int32", "Int64", "String", "RangeMin=", "RangeMax=", "/>", ">", "\\\"", "_"]
    write_dict("vtk_xml", [q(w) for w in xml])
    write_dict("plot3d", [q(w) for w in ["\\x00\\x00\\x00\\x02", "\\x00\\x00\\x00\\x01", "\\x7f\\xff\\xff\\xff",
                                          "\\xff\\xff\\xff\\xff", "\\x7f\\xc0\\x00\\x00", "\\x7f\\x80\\x00\\x00",
                                          "\\x3f\\x80\\x00\\x00", "--fcv-fuzz-next-file--"]])
    exo = ["CDF\\x01", "CDF\\x02", "\\x89HDF\\x0d\\x0a\\x1a\\x0a", "num_dim", "num_nodes", "num_elem", "num_el_blk",
           "num_el_in_blk1", "num_nod_per_el1", "connect1", "coordx", "coordy", "coordz", "coord", "elem_type", "HEX8", "TETRA",
           "eb_prop1", "eb_status", "time_whole", "name_nod_var", "vals_nod_var1", "num_nod_var", "num_elem_var", "vals_elem_var1eb1",
           "len_string", "len_name", "api_version", "version", "floating_point_word_size", "file_size", "title", "ID",
           "\\x00\\x00\\x00\\x0a", "\\x00\\x00\\x00\\x0b", "\\x00\\x00\\x00\\x0c"]
    write_dict("exodus", [q(w) for w in exo])
    write_dict("csv", [q(w) for w in [",", "\\\"", "\\\"\\\"", "\\x0d\\x0a", "\\x0a", "\\xef\\xbb\\xbf", "nan", "inf", "1e308",
                                       "1e999", "-0", "+", "0x1p3", "Miles_per_Gallon", "Name", "delay"]])
    write_dict("fen", [q(w) for w in ["/", " ", "8", "1", "w", "b", "-", "KQkq", "K", "Q", "k", "q", "P", "N", "B", "R", "p", "n", "r",
                                       "e3", "d6", "a3", "h6", "0", "100000", "100001", "\\x09", "\\x0a"]])
    write_dict("listing", [q(w) for w in [",", "\\\"", "\\x0a", "\\x0d\\x0a", "name", "size", "modified", "type", "directory", "text", "image",
                                           "archive", "code", "other", "2024-05-01", "T", "Z", "+01:00", "-12:00", ":60", ".5", "0000", "9999",
                                           "-02-29", "/", ".tar.gz", ".png", ".cpp", "1e308", "nan"]])
    write_dict("process_stream", [q(w) for w in [",", "\\x0a", "time", "L0", "T0", "L1", "T1", "T1b", "P0", "flow_feed", "flow_reflux", "S0",
                                                  "C0", "N0", "nan", "inf", "-inf", "1e308", "-0", "\\\""]])
    tokens = JSON_TOKENS
    fields = {
        "scene": literals(["core/scene.cpp", "core/camera.cpp", "core/transfer_function.cpp", "core/json_fields.cpp", "reference/twolevel/*.cpp",
                           "reference/rbf/rbf_scene.cpp", "reference/rbf/encoder*.cpp", "reference/rbf/scalar_points.cpp", "reference/parcoords/*.cpp",
                           "core/brush.cpp", "core/registry.cpp", "datasets/src/registry.cpp", "datasets/src/procedural.cpp", "datasets/src/phantoms.cpp",
                           "reference/*/technique.cpp"]),
        "rbf_model": literals(["reference/rbf/rbf_model.cpp"]),
        "brush": literals(["core/brush.cpp"]) + ["Miles_per_Gallon", "Cylinders", "Horsepower", "Weight_in_lbs", "x0", "x1", "x2", "x3", "a", "b", "c", "Name"],
        "suite": literals(["bench/runner/suite.cpp", "core/scene.cpp"]) + ["camera.azimuth", "camera.zoom", "image", "dataset"],
        "results": literals(["bench/runner/results_file.cpp", "bench/runner/compare.cpp", "bench/runner/record.cpp", "bench/runner/output_kinds.cpp"]),
        "geojson": literals(["reference/sdof/map_app.cpp"]) + ["FeatureCollection", "Feature", "features", "geometry", "properties", "coordinates",
                                                               "layer", "roads", "pois", "parks", "water"],
        "process_description": literals(["reference/processvis/process.cpp", "reference/processvis/lod.cpp", "reference/processvis/anchoring.cpp"])
                               + ["tank0", "tank1", "pump0", "pump1", "column0", "pipe3", "pipe4", "part0"],
    }
    fields["scene"] = fields["scene"] + literals(["reference/sdof/*.cpp", "reference/flowfc/*.cpp", "reference/processvis/*.cpp",
                                                  "datasets/src/procedural_flow.cpp", "datasets/src/procedural_plant.cpp"])
    for name, words in fields.items():
        write_dict(name, tokens + [qj(w) for w in sorted(set(words))])


if __name__ == "__main__":
    dicts()
    nrrd_seeds(); metaimage_seeds(); vtk_legacy_seeds(); vtk_xml_seeds(); plot3d_seeds(); exodus_seeds(); csv_seeds()
    scene_seeds(); rbf_model_seeds(); brush_seeds(); suite_seeds(); results_seeds()
    fen_seeds(); listing_seeds(); geojson_seeds(); process_description_seeds(); process_stream_seeds()
    for d in sorted(os.listdir(CORPUS)):
        files = glob.glob(os.path.join(CORPUS, d, "*"))
        total = sum(os.path.getsize(f) for f in files)
        print(f"{d:15s} {len(files):3d} seeds {total:8d} bytes")
        assert total <= 1024 * 1024, d
