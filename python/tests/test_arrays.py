"""Arrays in: every dtype and layout gives the same mesh; every bad array a clear error."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import sealdec


@pytest.fixture(scope="module")
def reference(dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    return [(p.vertices.copy(), p.faces.copy()) for p in d.parts], d.face_labels.copy()


def same_result(reference, vertices, faces) -> None:
    parts, labels = reference
    d = sealdec.decompose(vertices, faces)
    assert len(d.parts) == len(parts)
    for p, (v, f) in zip(d.parts, parts):
        np.testing.assert_array_equal(p.vertices, v)
        np.testing.assert_array_equal(p.faces, f)
    np.testing.assert_array_equal(d.face_labels, labels)


@pytest.mark.parametrize("dtype", [np.int32, np.uint32, np.int64, np.uint64, np.int16, np.uint16, np.intp])
def test_faces_of_any_integer_dtype(reference, dumbbell, dtype):
    same_result(reference, dumbbell.vertices, dumbbell.faces.astype(dtype))


def test_other_layouts_and_containers(reference, dumbbell):
    v, f = dumbbell.vertices, dumbbell.faces
    same_result(reference, np.asfortranarray(v), np.asfortranarray(f))
    # Every other row of a bigger array: strided, not contiguous.
    wide_v = np.zeros((2 * len(v), 3))
    wide_v[::2] = v
    wide_f = np.zeros((len(f), 6), dtype=np.int64)
    wide_f[:, ::2] = f
    assert not wide_v[::2].flags.c_contiguous and not wide_f[:, ::2].flags.c_contiguous
    same_result(reference, wide_v[::2], wide_f[:, ::2])
    # Big-endian data and plain lists.
    same_result(reference, v.astype(">f8"), f.astype(">i4"))
    same_result(reference, v.tolist(), f.tolist())


def test_float32_and_integer_coordinates_are_converted(dumbbell):
    v32 = dumbbell.vertices.astype(np.float32)
    d = sealdec.decompose(v32, dumbbell.faces)
    assert d.report["input"]["volume"] == pytest.approx(sealdec.decompose(v32.astype(np.float64),
                                                                          dumbbell.faces).report["input"]["volume"])
    cube = sealdec.shape("box", resolution=16)
    scaled = np.round(cube.vertices * 1000).astype(np.int64)
    assert sealdec.decompose(scaled, cube.faces).report["input"]["vertices"] == len(scaled)


def numpy_bytes_allocated(call) -> int:
    """The peak of NumPy's (and Python's) allocations while `call` runs."""
    tracemalloc.start()
    try:
        call()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_float64_and_int32_c_arrays_are_read_in_place():
    # A large mesh refused by the memory limit right after its arrays are read: the peak of
    # NumPy allocations shows whether the arrays were converted (copied) first.
    shape = sealdec.shape("box", resolution=200)
    v, f32, f64 = shape.vertices, shape.faces.astype(np.int32), shape.faces.astype(np.int64)

    def refused(vertices, faces):
        def call():
            with pytest.raises(sealdec.ResourceLimitError):
                sealdec.decompose(vertices, faces, max_memory=1)
        return call

    in_place = min(numpy_bytes_allocated(refused(v, f32)), numpy_bytes_allocated(refused(v, shape.faces)))
    assert in_place < v.nbytes / 20
    # The other dtypes go through a converted copy, which the same measure sees.
    assert numpy_bytes_allocated(refused(v.astype(np.float32), f32)) >= v.nbytes
    assert numpy_bytes_allocated(refused(v, np.asfortranarray(f32))) >= f64.nbytes


BOX = sealdec.shape("box", resolution=16)
V, F = BOX.vertices, BOX.faces


def nan_at(i):
    v = V.copy()
    v[i, 1] = np.nan
    return v


def inf_at(i):
    v = V.copy()
    v[i, 2] = -np.inf
    return v


def face_value(i, k, value, dtype=np.int64):
    f = F.astype(dtype)
    f[i, k] = value
    return f


@pytest.mark.parametrize("vertices, faces, message", [
    (V[:, :2], F, r"vertices must be an \(n, 3\) array of coordinates; got an array of shape \(\d+, 2\)"),
    (V.ravel(), F, r"vertices must be an \(n, 3\) array .* shape \(\d+,\)"),
    (V[None], F, r"vertices must be an \(n, 3\) array .* shape \(1, \d+, 3\)"),
    (np.float64(1.0), F, r"vertices must be an \(n, 3\) array .* shape \(\)"),
    (None, F, "vertices is None"),
    (V.astype(complex), F, "vertices must hold real numbers; got dtype complex128"),
    (V > 0, F, "vertices must hold real numbers; got dtype bool"),
    (V.astype(str), F, "vertices must hold real numbers; got dtype <U"),
    ([[0, 0, 0], [1, 0]], F, "vertices cannot be read as an array"),
    (nan_at(7), F, r"vertices\[7\] = \(.*, nan, .*\) is not finite"),
    (inf_at(3), F, r"vertices\[3\] = \(.*, -inf\) is not finite"),
    (V, F[:, :2], r"faces must be an \(m, 3\) array of vertex indices; got an array of shape \(\d+, 2\)"),
    (V, F.ravel(), r"faces must be an \(m, 3\) array"),
    (V, F.astype(np.float64), r"faces must hold integer vertex indices; got dtype float64 \(whole numbers convert"),
    (V, F > 0, "faces must hold integer vertex indices; got dtype bool"),
    (V, face_value(5, 1, len(V)), rf"faces\[5, 1\] = {len(V)} is out of range: there are {len(V)} vertices"),
    (V, face_value(2, 0, 2**40), r"faces\[2, 0\] = 1099511627776 is out of range"),
    (V, face_value(9, 2, -1), r"faces\[9, 2\] = -1 is negative: vertex indices count from 0"),
    (V, face_value(9, 2, -1, np.int32), r"faces\[9, 2\] = -1 is negative"),
    (V, face_value(0, 0, 2**32 + 1, np.uint64), r"faces\[0, 0\] = 4294967297 is out of range"),
    (V, face_value(4, 2, len(V), np.uint32), r"faces\[4, 2\] = \d+ is out of range"),
])
def test_bad_arrays_raise_a_clear_value_error(vertices, faces, message):
    with pytest.raises(sealdec.InvalidArgumentError, match=message) as caught:
        sealdec.decompose(vertices, faces)
    assert isinstance(caught.value, ValueError) and caught.value.exit_status == 2
    # The same checks wherever arrays come in.
    with pytest.raises(sealdec.InvalidArgumentError, match=message):
        sealdec.segment(vertices, faces)


@pytest.mark.parametrize("labels, message", [
    (np.zeros(len(F) - 1, dtype=np.int32), rf"labels has {len(F) - 1} labels but the mesh has {len(F)} faces"),
    (np.zeros((len(F), 1), dtype=np.int32), r"labels must be a 1-D array, one label per face; got .* shape"),
    (np.zeros(len(F)), "labels must hold integer labels; got dtype float64"),
    (np.full(len(F), 2**31, dtype=np.int64), r"labels\[0\] = 2147483648 does not fit a 32-bit label"),
    (np.full(len(F), -2**31 - 1, dtype=np.int64), r"labels\[0\] = -2147483649 does not fit"),
])
def test_bad_labels(labels, message):
    with pytest.raises(sealdec.InvalidArgumentError, match=message):
        sealdec.decompose(V, F, labels=labels)


def test_meshes_the_library_refuses_keep_its_errors():
    with pytest.raises(sealdec.OpenMeshError):
        sealdec.decompose(V, F[:0], repair="never")
    with pytest.raises(sealdec.Error):
        sealdec.decompose(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32))
    flipped = F[:, ::-1]
    with pytest.raises(sealdec.BadOrientationError) as caught:
        sealdec.decompose(V, flipped, repair="never")
    assert caught.value.exit_status == 12
    with pytest.warns(sealdec.SealdecWarning, match="inside out"):
        assert sealdec.decompose(V, flipped).repair["method"] == "flipped"
