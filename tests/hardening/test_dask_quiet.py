"""Issue 8, item 6: the ensemble's LocalCluster has no dashboard on 8787 and stays quiet."""

import logging

import pytest

from featherstar.dispersal.cluster import dask_client as _client
from featherstar.errors import InputError


def _status_code(port):
    import urllib.error
    import urllib.request

    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=5) as r:
            return r.status
    except urllib.error.HTTPError as exc:
        return exc.code


def test_local_cluster_binds_no_dashboard_and_logs_nothing(caplog):
    root = logging.getLogger()
    handler = logging.StreamHandler()         # as pyTMD's basicConfig leaves the root logger
    root.addHandler(handler)
    caplog.set_level(logging.INFO)
    try:
        with _client(1, None) as client:
            info = client.scheduler_info()
            assert client.submit(sum, [1, 2]).result() == 3
            scheduler = client.cluster.scheduler
            ports = [s.getsockname() for s in scheduler.http_server._sockets.values()]
            status = _status_code(ports[0][1])
    finally:
        root.removeHandler(handler)
    # only the scheduler's health endpoint, on a free loopback port: no dashboard pages
    assert info["services"]["dashboard"] == ports[0][1] and status == 404
    assert ports and all(host == "127.0.0.1" and port != 8787 for host, port, *_ in ports)
    chatter = [r for r in caplog.records if r.name.startswith("distributed")
               and r.levelno < logging.ERROR]
    assert chatter == []
    assert logging.getLogger("distributed.scheduler").level != logging.ERROR  # restored


def test_malformed_scheduler_is_one_clear_error():
    # (an unreachable one is a case of the bad-input corpus)
    with pytest.raises(InputError, match="not a scheduler address"), _client(1, "nonsense"):
        pass
