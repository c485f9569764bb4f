"""The `section_codec(codec)` process of schemas/cylacc.ksy for the generated Python parser:
codec 0 (none) returns the stored bytes, codec 1 (zstd) decodes exactly one zstd frame whose
header records its content size. zstd comes from the system's libzstd through ctypes, so the
tests need no Python package beyond the project's virtualenv.
"""
import ctypes
import ctypes.util

_ZSTD_CONTENTSIZE_UNKNOWN = (1 << 64) - 1
_ZSTD_CONTENTSIZE_ERROR = (1 << 64) - 2


def _load_libzstd():
    name = ctypes.util.find_library("zstd") or "libzstd.so.1"
    lib = ctypes.CDLL(name)
    lib.ZSTD_getFrameContentSize.restype = ctypes.c_ulonglong
    lib.ZSTD_getFrameContentSize.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    lib.ZSTD_findFrameCompressedSize.restype = ctypes.c_size_t
    lib.ZSTD_findFrameCompressedSize.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    lib.ZSTD_decompress.restype = ctypes.c_size_t
    lib.ZSTD_decompress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p, ctypes.c_size_t]
    lib.ZSTD_isError.restype = ctypes.c_uint
    lib.ZSTD_isError.argtypes = [ctypes.c_size_t]
    return lib


_zstd = _load_libzstd()


def zstd_decode(data):
    """The content of the single zstd frame `data`; raises ValueError for anything else."""
    size = _zstd.ZSTD_getFrameContentSize(data, len(data))
    if size in (_ZSTD_CONTENTSIZE_UNKNOWN, _ZSTD_CONTENTSIZE_ERROR):
        raise ValueError("not a zstd frame with a recorded content size")
    if _zstd.ZSTD_findFrameCompressedSize(data, len(data)) != len(data):
        raise ValueError("the stored bytes are not exactly one zstd frame")
    out = ctypes.create_string_buffer(max(size, 1))
    got = _zstd.ZSTD_decompress(out, size, data, len(data))
    if _zstd.ZSTD_isError(got) or got != size:
        raise ValueError("zstd frame decodes to %s bytes, its header says %d" % (got, size))
    return out.raw[:size]


class SectionCodec:
    def __init__(self, codec):
        if codec not in (0, 1):
            raise ValueError("unknown codec %d" % codec)
        self.codec = codec

    def decode(self, data):
        return bytes(data) if self.codec == 0 else zstd_decode(bytes(data))
