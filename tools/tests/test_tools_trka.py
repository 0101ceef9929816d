"""trka bindings: the C encoders and parsers as seen from Python."""
import pytest

from trktools import trka

ADAPTERS = ["nrf", "sensniff", "ti", "xbee", "xbee2", "node", "candump", "csv"]


def test_lists_the_adapters():
    names = [n for n, _ in trka.adapters()]
    assert names == ADAPTERS
    assert all(desc for _, desc in trka.adapters())


@pytest.mark.parametrize("adapter", ADAPTERS)
def test_encode_decode_round_trip_in_any_chunking(adapter):
    frames = [trka.Frame(tag=0x1001 + i, rssi_dbm=-40.0 - i, ap=7, seq=i, lqi=90, channel=15,
                         t=1700000000000000 + i * 100000, t_kind=trka.T_UNIX)
              for i in range(20)]
    data = b"".join(trka.encode(adapter, f) for f in frames)
    if adapter == "csv":
        data = (trka.csv_header() + "\n").encode() + data
    whole = trka.decode(adapter, data)
    p = trka.Parser(adapter)
    bytewise = [f for i in range(len(data)) for f in p.feed(data[i:i + 1])] + p.finish()
    assert [(f.tag, f.rssi_dbm) for f in whole] == [(f.tag, f.rssi_dbm) for f in frames]
    assert bytewise == whole
    assert p.counters()["frames_good"] == len(frames)


def test_garbage_is_counted_and_skipped():
    good = trka.encode("sensniff", trka.Frame(tag=0x11f4, rssi_dbm=-60, seq=1))
    p = trka.Parser("sensniff")
    got = p.feed(b"\x00garbage\xff" + good + b"junk" + good)
    assert [f.tag for f in got] == [0x11f4, 0x11f4]
    c = p.counters()
    assert c["frames_good"] == 2 and c["bytes_skipped"] >= 13


def test_errors():
    with pytest.raises(KeyError, match="unknown adapter 'nope'"):
        trka.Parser("nope")
    with pytest.raises(trka.TrkaError) as e:   # the node protocol must name the node
        trka.encode("node", trka.Frame(tag=1, rssi_dbm=-50))
    assert e.value.status == -1
    assert "invalid argument" in str(e.value)


def test_parser_memory_follows_the_library():
    """The handle is as big as this libtrka.so says (trka_parser_size()), not a guess: a
    library built with a larger TRKA_BUF_SIZE must not overrun it."""
    n = trka.parser_size()
    assert 64 <= n < (1 << 20)
    p = trka.Parser("nrf")
    ffi, _ = trka._load()
    assert ffi.sizeof(p._mem) == (n + 7) // 8 * 8
    assert int(ffi.cast("uintptr_t", p._p)) % 8 == 0
