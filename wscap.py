import sys, socket, json, contextlib, time
sys.path.insert(0, "/work/wt/review15/tests/station")
from pathlib import Path
from harness import make_settings, run_station
from websockets.sync.client import connect
settings = make_settings(Path("/tmp/r15/wscap"), "socket://127.0.0.1:18931", host="0.0.0.0", ws_total=32, http_port=18917)
with run_station(settings, bind="0.0.0.0") as st:
    def ws_from(src):
        s = socket.create_connection(("192.0.2.2", 18917), source_address=(src, 0))
        return connect(f"ws://192.0.2.2:18917/api/v1/ws", sock=s, open_timeout=5)
    with contextlib.ExitStack() as stack:
        n = 0
        for src in ("192.0.2.2", "172.17.0.1"):
            for _ in range(16):
                w = stack.enter_context(ws_from(src)); json.loads(w.recv(timeout=5)); n += 1
        print("LAN watchers holding", n, "WebSockets from 2 addresses")
        with connect("ws://127.0.0.1:18917/api/v1/ws", open_timeout=5) as local:
            try: print("operator dashboard got:", local.recv(timeout=5)[:60])
            except Exception as e: print("operator dashboard refused:", local.close_code, local.close_reason)
