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

#: widest packed integer unpacked here (eccodes allows more; wider ones are left to it)
MAX_BITS = 32


def byte_span(first, count, bits_per_value):
    """(first byte, number of bytes) of data holding values ``first`` to ``first + count - 1``,
    counted from the start of the packed data."""
    start_bit = first * bits_per_value
    end_bit = (first + count) * bits_per_value
    start = start_bit // 8
    return start, (end_bit + 7) // 8 - start


def unpack(buf, first, count, bits_per_value, reference, binary_scale, decimal_scale):
    """Values ``first`` to ``first + count - 1`` of a simple-packed field [float64].

    ``buf`` holds the bytes given by :func:`byte_span` for the same ``first``, ``count`` and
    ``bits_per_value`` (so it starts at the byte holding the first value's first bit).
    """
    if not 0 <= bits_per_value <= MAX_BITS:
        raise ValueError(f"{bits_per_value} bits per value: at most {MAX_BITS} unpacked here")
    with np.errstate(over="ignore", under="ignore"):  # as eccodes: scale factors out of range
        d = np.power(10.0, -float(decimal_scale))  # give inf or 0, not an exception
        s = np.ldexp(1.0, int(binary_scale))
    if bits_per_value == 0:  # a constant field
        return np.full(count, reference * d)
    raw = np.frombuffer(buf, dtype=np.uint8)
    skip = first * bits_per_value % 8
    if skip == 0 and bits_per_value in (8, 16, 32):
        x = raw[:count * bits_per_value // 8].view(f">u{bits_per_value // 8}")
    else:
        bits = np.unpackbits(raw)[skip:skip + count * bits_per_value]
        weights = np.left_shift(np.uint64(1), np.arange(bits_per_value - 1, -1, -1,
                                                        dtype=np.uint64))
        x = bits.reshape(count, bits_per_value).astype(np.uint64) @ weights
    with np.errstate(over="ignore", invalid="ignore"):
        return (x.astype(np.float64) * s + reference) * d
