"""Simple packing, decoded with numpy for the rows a route needs.

A GRIB field in simple packing (GRIB 2 data representation template 5.0; GRIB 1 grid-point
simple packing) stores each value as an unsigned integer ``X`` of ``bits_per_value`` bits, one
after the other from the start of the data section, and the value is ([1], regulation 92.9.4)::

    Y = (R + X * 2**E) * 10**(-D)

with ``R`` the reference value, ``E`` the binary and ``D`` the decimal scale factor. eccodes
decodes the whole field; a route needs a band of rows of it (its bounding box), so windcur
reads only the bytes of those rows and unpacks them here, at about a hundredth of the cost of a
global decode. The parameters come from eccodes' own keys; any field this does not cover (a
bitmap, another packing, columns stored consecutively) is left to eccodes.

References
----------
.. [1] WMO Manual on Codes (WMO-No. 306), Volume I.2, FM 92 GRIB: regulation 92.9.4 and
   GRIB 2 template 5.0 / 7.0; GRIB 1 section 4 (binary data section).
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import as_strided

#: widest packed integer unpacked here (eccodes allows more; wider ones are left to it)
MAX_BITS = 32


def byte_span(first, count, bits_per_value):
    """(first byte, number of bytes), counted from the start of the packed data, of the values
    ``first`` to ``first + count - 1``: from the value at or before ``first`` whose index is a
    multiple of 8 (which starts on a byte: eight values fill ``bits_per_value`` bytes)."""
    start = (first - first % 8) * bits_per_value // 8
    end_bit = (first + count) * bits_per_value
    return start, (end_bit + 7) // 8 - start


def unpack(buf, first, count, bits_per_value, reference, binary_scale, decimal_scale):
    """Values ``first`` to ``first + count - 1`` of a simple-packed field [float64].

    ``buf`` holds the bytes given by :func:`byte_span` for the same ``first``, ``count`` and
    ``bits_per_value``. A field of 0 bits is the constant ``reference``, unscaled, as eccodes
    reads (and writes) it.
    """
    if not 0 <= bits_per_value <= MAX_BITS:
        raise ValueError(f"{bits_per_value} bits per value: at most {MAX_BITS} unpacked here")
    if bits_per_value == 0:  # a constant field
        return np.full(count, float(reference))
    d = _power(-int(decimal_scale), 10.0)
    s = _power(int(binary_scale), 2.0)
    lead = first % 8
    x = _integers(np.frombuffer(buf, dtype=np.uint8), lead + count, bits_per_value)[lead:]
    with np.errstate(over="ignore", invalid="ignore"):
        return (x * s + reference) * d


def _power(exponent, base):
    """``base ** exponent`` as eccodes computes it (grib_power: one multiplication or division
    at a time, so 10^-5 is 1/10/10/10/10/10, not the nearest double to 1e-5); out of range it
    gives inf or 0, as eccodes does, not an exception."""
    out = 1.0
    for _ in range(min(abs(exponent), 2200)):  # beyond, inf or 0 already
        out = out / base if exponent < 0 else out * base  # floats: inf or 0, no exception
    return out


def _integers(raw, count, bits):
    """The first ``count`` unsigned integers of ``bits`` bits each, big-endian, one after the
    other from the first bit of the bytes ``raw`` [float64].

    Eight values fill ``bits`` bytes, so the k-th value of every group of eight starts at the
    same bit of its group's bytes: for each k, the 8 bytes from the one holding it are read as
    one big-endian integer (a strided view, no copy) and shifted into place; a few numpy
    passes a value whatever the width."""
    if bits in (8, 16, 32):
        return raw[:count * bits // 8].view(f">u{bits // 8}").astype(np.float64)
    groups = -(-count // 8)
    buf = np.zeros(groups * bits + 8, dtype=np.uint8)  # 8 bytes past the last group
    n = min(len(raw), groups * bits)
    buf[:n] = raw[:n]
    out = np.empty((groups, 8), dtype=np.float64)
    mask = np.uint64((1 << bits) - 1)
    for k in range(8):
        b0, shift = divmod(k * bits, 8)
        window = as_strided(buf[b0:], shape=(groups, 8), strides=(bits, 1), writeable=False)
        word = window.view(">u8")[:, 0].astype(np.uint64)
        out[:, k] = (word >> np.uint64(64 - bits - shift)) & mask
    return out.ravel()[:count]
