#!/usr/bin/env python3
"""Soak test of `nctd serve` (issue 31), loopback only, bounded in time and count.

Starts `nctd serve --port 0` and, all at once for --duration seconds (default 60):
  slow      clients that trickle bytes: half send a request line and headers one byte every
            --trickle-s seconds (the server must close them at --request-timeout, no reply),
            half send their headers whole and then a declared body one byte at a time (408);
  deep      bodies nested far beyond the parser's depth limit ({"a": ... 100 000 deep, 500 000
            nested arrays, a deep warm_start) to /solve and /check (400);
  bomb      a small gzip body that inflates to --bomb-mb MiB, far beyond --max-body-mb (413),
            and a chunked body streamed past the limit (413);
  burst     every --burst-every seconds, --burst connections opened at once, each one GET
            /health or /methods (200);
  normal    /solve (--solve-s seconds each) and /check of the small days of examples/ (200, or
            503 when the pool is full);
while a checker, in a process of its own (so that the load generators' threads cannot delay it),
opens a new connection for GET /health every --health-every seconds and times it from connect
to the last byte of the reply.

Prints how it ran (date, machine, load, options, the server's command line), then requests sent
and status counts per kind, p50/p99 latency of the health checks and the normal requests, the
health checks' worst latency and how many took over --health-limit-ms (100), the server's RSS
(/proc/PID/status) before, at its peak and after, and whether the server was still up at the
end (then SIGTERM, and how long it took to exit). Exit 1 when a health check took longer than
the limit or got no answer, the server died, or any reply was a 500; 0 otherwise.

  bench/soak_serve.py --nctd build/nctd                    # 60 s
  bench/soak_serve.py --nctd build/nctd --duration 20 --slow 30 --burst 48

Python 3 standard library only.
"""
import argparse
import http.client
import json
import multiprocessing
import os
import platform
import random
import select
import signal
import socket
import subprocess
import sys
import threading
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def now():
    return time.monotonic()


def percentile(values, p):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(p * (len(v) - 1) + 0.5))]


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def loadavg():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def status_of(reply):
    """The status code of a raw HTTP reply, or None."""
    if not reply.startswith(b"HTTP/1."):
        return None
    try:
        return int(reply[9:12])
    except ValueError:
        return None


def raw_request(port, data, timeout=30.0, shut_write=False):
    """Sends bytes on a new connection and reads until the server closes: (status or an outcome, seconds)."""
    t0 = now()
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
            s.sendall(data)
            if shut_write:
                s.shutdown(socket.SHUT_WR)
            reply = b""
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                reply += chunk
                if b"\r\n\r\n" in reply and _complete(reply):
                    break
    except socket.timeout:
        return "client-timeout", now() - t0
    except ConnectionResetError:
        return "reset", now() - t0
    except OSError as e:
        return f"error:{e.errno}", now() - t0
    st = status_of(reply)
    return (st if st is not None else "closed"), now() - t0


def _complete(reply):
    head, _, body = reply.partition(b"\r\n\r\n")
    for line in head.split(b"\r\n")[1:]:
        k, _, v = line.partition(b":")
        if k.strip().lower() == b"content-length":
            try:
                return len(body) >= int(v.strip())
            except ValueError:
                return False
    return False


def http_request(port, method, path, body=None, headers=None, timeout=60.0):
    """A plain request on a new connection through http.client: (status or an outcome, seconds)."""
    t0 = now()
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        conn.request(method, path, body=body, headers=headers or {})
        r = conn.getresponse()
        r.read()
        return r.status, now() - t0
    except socket.timeout:
        return "client-timeout", now() - t0
    except ConnectionResetError:
        return "reset", now() - t0
    except (http.client.HTTPException, OSError) as e:
        return type(e).__name__, now() - t0
    finally:
        conn.close()


# ---------------------------------------------------------------------------------------------------------------
# The health checker: its own process, one new connection per check.

def checker_main(port, every_s, stop_at, out_queue):
    request = b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
    results = []  # (seconds since start, latency s, status)
    t_start = now()
    next_at = t_start
    while now() < stop_at:
        st, lat = raw_request(port, request, timeout=5.0)
        results.append((now() - t_start, lat, st))
        next_at += every_s
        delay = next_at - now()
        if delay > 0:
            time.sleep(delay)
        else:
            next_at = now()
    out_queue.put(results)


# ---------------------------------------------------------------------------------------------------------------
# The load generators (threads of this process).

class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.sent = {}
        self.status = {}
        self.latency = {}

    def add(self, kind, status, seconds):
        with self.lock:
            self.sent[kind] = self.sent.get(kind, 0) + 1
            counts = self.status.setdefault(kind, {})
            counts[str(status)] = counts.get(str(status), 0) + 1
            self.latency.setdefault(kind, []).append(seconds)


def slow_headers(port, trickle_s, stop, tally, cap):
    """A request line and headers, one byte every trickle_s, until the server closes the connection."""
    text = b"POST /solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nX-Slow: " + b"a" * 4000
    while not stop.is_set() and tally.sent.get("slow-headers", 0) < cap:
        t0 = now()
        outcome = "closed"
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
                for b in text:
                    if stop.is_set():
                        outcome = "stopped"
                        break
                    s.sendall(bytes([b]))
                    s.settimeout(trickle_s)
                    try:
                        got = s.recv(65536)
                        if not got:
                            break  # closed by the server, as it must be
                        outcome = status_of(got) or "garbage"
                        break
                    except socket.timeout:
                        continue
                else:
                    outcome = "all-sent"
        except (BrokenPipeError, ConnectionResetError):
            outcome = "closed"
        except OSError as e:
            outcome = f"error:{e.errno}"
        if outcome != "stopped":
            tally.add("slow-headers", outcome, now() - t0)


def slow_body(port, trickle_s, stop, tally, cap):
    """Whole headers, then a declared 100 000-byte body one byte every trickle_s: 408 at the body deadline."""
    head = (b"POST /check HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            b"Content-Length: 100000\r\n\r\n")
    while not stop.is_set() and tally.sent.get("slow-body", 0) < cap:
        t0 = now()
        outcome = "closed"
        reply = b""
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
                s.sendall(head)
                for _ in range(100000):
                    if stop.is_set():
                        outcome = "stopped"
                        break
                    s.sendall(b" ")
                    s.settimeout(trickle_s)
                    try:
                        got = s.recv(65536)
                        if not got:
                            break
                        reply += got
                        outcome = status_of(reply) or "garbage"
                        break
                    except socket.timeout:
                        continue
        except (BrokenPipeError, ConnectionResetError):
            outcome = status_of(reply) or "closed"
        except OSError as e:
            outcome = f"error:{e.errno}"
        if outcome != "stopped":
            tally.add("slow-body", outcome, now() - t0)


def deep_bodies():
    day = json.load(open(os.path.join(ROOT, "examples", "worked-example.json")))
    with_day = json.dumps({"instance": day}).encode()[:-1]
    depth = 100000
    return [
        ("/solve", b'{"a": ' * depth + b"1" + b"}" * depth),                      # 600 kB of nested objects
        ("/check", b"[" * 500000 + b"]" * 500000),                                  # 1 MB of nested arrays
        ("/solve", with_day + b', "warm_start": ' + b'{"routes": ' * 70000 + b"[]" + b"}" * 70001),  # a deep plan
        ("/solve", with_day + b', "x": ' + b"[" * 70000 + b"]" * 70000 + b"}"),  # a deep unknown key
    ]


def deep(port, stop, tally, cap):
    bodies = deep_bodies()
    i = 0
    while not stop.is_set() and tally.sent.get("deep", 0) < cap:
        path, body = bodies[i % len(bodies)]
        i += 1
        st, lat = http_request(port, "POST", path, body, {"Content-Type": "application/json"})
        tally.add("deep", st, lat)


def gzip_bomb(inflated_mb):
    c = zlib.compressobj(9, zlib.DEFLATED, 31)  # 31: a gzip stream
    zeros = b" " * (1 << 20)
    out = [c.compress(b"[")]
    for _ in range(inflated_mb):
        out.append(c.compress(zeros))
    out.append(c.compress(b"]"))
    out.append(c.flush())
    return b"".join(out)


def bomb(port, bomb_body, chunked_mb, stop, tally, cap):
    i = 0
    while not stop.is_set() and tally.sent.get("bomb", 0) < cap:
        i += 1
        if i % 2:
            st, lat = http_request(port, "POST", "/solve", bomb_body,
                                   {"Content-Type": "application/json", "Content-Encoding": "gzip"})
        else:
            st, lat = chunked_flood(port, chunked_mb)
        tally.add("bomb", st, lat)


def chunked_flood(port, mb):
    """A chunked body of mb MiB of blanks; the server must answer 413 once the decoded count passes its limit."""
    t0 = now()
    chunk = b" " * 65536
    frame = b"%x\r\n" % len(chunk) + chunk + b"\r\n"
    reply = b""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
            s.sendall(b"POST /solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                      b"Transfer-Encoding: chunked\r\n\r\n")
            for _ in range(mb * 16):  # 16 chunks per MiB
                if select.select([s], [], [], 0)[0]:
                    break  # answered before the end: stop sending
                try:
                    s.sendall(frame)
                except (BrokenPipeError, ConnectionResetError):
                    break
            else:
                s.sendall(b"0\r\n\r\n")
            while not _complete(reply):
                try:
                    got = s.recv(65536)
                except (ConnectionResetError, socket.timeout):
                    break
                if not got:
                    break
                reply += got
    except OSError as e:
        if not reply:
            return f"error:{e.errno}", now() - t0
    return status_of(reply) or "closed", now() - t0


def burst(port, size, every_s, stop, tally, cap):
    def one(path):
        st, lat = raw_request(port, f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n".encode(),
                              timeout=20.0)
        tally.add("burst", st, lat)

    while not stop.is_set() and tally.sent.get("burst", 0) + size <= cap:
        threads = [threading.Thread(target=one, args=("/health" if k % 2 else "/methods",)) for k in range(size)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        stop.wait(every_s)


def normal(port, days, solve_s, seed, stop, tally, cap):
    rng = random.Random(seed)
    while not stop.is_set() and tally.sent.get("normal", 0) < cap:
        name, day = rng.choice(days)
        if rng.random() < 0.5:
            body = json.dumps({"instance": day, "options": {"time-limit": solve_s}}).encode()
            path = "/solve"
        else:
            body = json.dumps(day).encode()
            path = "/check"
        st, lat = http_request(port, "POST", path, body, {"Content-Type": "application/json"})
        tally.add("normal", st, lat)
        tally.add(f"normal {path}", st, lat)


# ---------------------------------------------------------------------------------------------------------------

def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = "?"
    try:
        with open("/proc/meminfo") as f:
            mem = f"{int(f.readline().split()[1]) // 1024} MiB"
    except OSError:
        pass
    return f"{platform.node()}, {platform.system()} {platform.release()}, {cpu} x {os.cpu_count()}, {mem}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nctd", default=os.path.join(ROOT, "build", "nctd"), help="the nctd binary")
    ap.add_argument("--duration", type=float, default=60, help="seconds of load (default 60)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--queue", type=int, default=8)
    ap.add_argument("--max-body-mb", type=float, default=8)
    ap.add_argument("--request-timeout", type=float, default=10)
    ap.add_argument("--slow", type=int, default=20, help="trickling clients (half headers, half bodies)")
    ap.add_argument("--trickle-s", type=float, default=1.0, help="seconds between a slow client's bytes")
    ap.add_argument("--burst", type=int, default=32, help="connections opened at once per burst")
    ap.add_argument("--burst-every", type=float, default=3.0)
    ap.add_argument("--bomb-mb", type=int, default=1024, help="MiB a gzip bomb inflates to")
    ap.add_argument("--chunked-mb", type=int, default=32, help="MiB of a chunked flood")
    ap.add_argument("--normal", type=int, default=2, help="clients sending /solve and /check of examples/")
    ap.add_argument("--solve-s", type=float, default=0.2, help="time limit of the normal solves")
    ap.add_argument("--health-every", type=float, default=0.1)
    ap.add_argument("--health-limit-ms", type=float, default=100)
    ap.add_argument("--max-requests", type=int, default=100000, help="cap on the requests of each kind")
    args = ap.parse_args()
    if not (0 < args.duration <= 3600):
        ap.error("--duration must be in (0, 3600] seconds")

    days = []
    for name in ("maebashi-sim-20-0001.json", "worked-example.json", "dropoff-example.json"):
        with open(os.path.join(ROOT, "examples", name)) as f:
            days.append((name, json.load(f)))
    t = now()
    bomb_body = gzip_bomb(args.bomb_mb)
    bomb_build_s = now() - t

    cmd = [args.nctd, "serve", "--port", "0", "--workers", str(args.workers), "--queue", str(args.queue),
           "--max-body-mb", str(args.max_body_mb), "--request-timeout", str(args.request_timeout)]

    print("# nctd serve soak test (bench/soak_serve.py)")
    print(f"date:     {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}")
    print(f"machine:  {machine()}")
    print(f"load:     {loadavg()} (1, 5, 15 min) before")
    print(f"python:   {platform.python_version()}")
    print(f"command:  {' '.join(sys.argv)}")
    print(f"server:   {' '.join(cmd)}")
    print(f"load mix: {args.slow} slow clients (1 byte / {args.trickle_s} s), deep bodies, gzip bomb "
          f"{len(bomb_body)} bytes -> {args.bomb_mb} MiB (built in {bomb_build_s:.1f} s), chunked {args.chunked_mb} MiB, "
          f"bursts of {args.burst} connections every {args.burst_every} s, {args.normal} normal clients "
          f"(solve {args.solve_s} s / check), /health every {args.health_every} s on a new connection, "
          f"{args.duration} s, at most {args.max_requests} requests per kind")
    sys.stdout.flush()

    server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = server.stdout.readline()
    if "listening on http://" not in line:
        print(f"the server did not start: {line!r} {server.stderr.read()!r}")
        return 1
    port = int(line.strip().split(":")[-1].split()[0])
    # Drain its output so that it never blocks on a full pipe.
    threading.Thread(target=lambda: server.stdout.read(), daemon=True).start()
    threading.Thread(target=lambda: server.stderr.read(), daemon=True).start()
    st, _ = http_request(port, "GET", "/health")
    if st != 200:
        print(f"the server's /health answered {st}")
        return 1
    rss_before = rss_kb(server.pid)

    tally = Tally()
    stop = threading.Event()
    t_start = now()
    stop_at = t_start + args.duration
    ctx = multiprocessing.get_context("fork")  # before the load's threads start
    results = ctx.Queue()
    checker = ctx.Process(target=checker_main, args=(port, args.health_every, stop_at, results))
    checker.start()

    cap = args.max_requests
    threads = []
    for k in range(args.slow):
        fn = slow_headers if k % 2 == 0 else slow_body
        threads.append(threading.Thread(target=fn, args=(port, args.trickle_s, stop, tally, cap)))
    threads.append(threading.Thread(target=deep, args=(port, stop, tally, cap)))
    threads.append(threading.Thread(target=bomb, args=(port, bomb_body, args.chunked_mb, stop, tally, cap)))
    threads.append(threading.Thread(target=burst, args=(port, args.burst, args.burst_every, stop, tally, cap)))
    for k in range(args.normal):
        threads.append(threading.Thread(target=normal, args=(port, days, args.solve_s, k, stop, tally, cap)))
    for t in threads:
        t.daemon = True
        t.start()

    rss_peak = rss_before
    rss_marks = []  # (seconds, kB) every tenth of the run
    next_mark = t_start
    while now() < stop_at and server.poll() is None:
        rss = rss_kb(server.pid)
        rss_peak = max(rss_peak, rss)
        if now() >= next_mark:
            rss_marks.append((now() - t_start, rss))
            next_mark += args.duration / 10
        time.sleep(0.25)
    health = results.get(timeout=args.duration + 30)
    checker.join(timeout=10)
    stop.set()
    for t in threads:
        t.join(timeout=40)
    still_running = [t for t in threads if t.is_alive()]
    load_after = loadavg()

    up = server.poll() is None
    final_health = http_request(port, "GET", "/health", timeout=5)[0] if up else None
    time.sleep(1)
    rss_after = rss_kb(server.pid) if up else -1
    stop_s, exit_code = None, server.poll()
    if up:
        t = now()
        server.send_signal(signal.SIGTERM)
        try:
            exit_code = server.wait(timeout=30)
            stop_s = now() - t
        except subprocess.TimeoutExpired:
            server.kill()
            exit_code = server.wait()

    # Figures.
    print(f"load:     {load_after} (1, 5, 15 min) after")
    print()
    print("kind           sent  statuses (count)                                   p50 ms    p99 ms    max ms")
    for kind in sorted(tally.sent):
        lat = [x * 1000 for x in tally.latency[kind]]
        counts = ", ".join(f"{k}: {v}" for k, v in sorted(tally.status[kind].items()))
        print(f"{kind:<13} {tally.sent[kind]:>5}  {counts:<50} {percentile(lat, 0.5):>8.1f}  "
              f"{percentile(lat, 0.99):>8.1f}  {max(lat):>8.1f}")
    h_lat = [lat * 1000 for _, lat, st in health if st == 200]
    h_bad = [(at, st) for at, _, st in health if st != 200]
    over = [(at, lat * 1000) for at, lat, st in health if lat * 1000 > args.health_limit_ms]
    h_counts = {}
    for _, _, st in health:
        h_counts[str(st)] = h_counts.get(str(st), 0) + 1
    print(f"{'health':<13} {len(health):>5}  {', '.join(f'{k}: {v}' for k, v in sorted(h_counts.items())):<50} "
          f"{percentile(h_lat, 0.5):>8.1f}  {percentile(h_lat, 0.99):>8.1f}  {max(h_lat or [float('nan')]):>8.1f}")
    print()
    print(f"/health: {len(health)} checks, worst {max(h_lat or [float('nan')]):.1f} ms, "
          f"{len(over)} over {args.health_limit_ms:g} ms"
          + (" (at " + ", ".join(f"{at:.1f} s: {ms:.0f} ms" for at, ms in over[:10]) + ")" if over else "")
          + (f", {len(h_bad)} without a 200 (first at {h_bad[0][0]:.1f} s: {h_bad[0][1]})" if h_bad else ""))
    print(f"server RSS: {rss_before / 1024:.1f} MiB before, {rss_peak / 1024:.1f} MiB peak, "
          + (f"{rss_after / 1024:.1f} MiB after (1 s after the load)" if rss_after >= 0 else "gone after"))
    print("server RSS during the run: " + ", ".join(f"{at:.0f} s: {kb / 1024:.0f}" for at, kb in rss_marks) + " MiB")
    print(f"server up at the end: {'yes' if up else 'NO (exit ' + str(exit_code) + ')'}"
          + (f", /health {final_health}" if up else "")
          + (f"; SIGTERM: exit {exit_code} after {stop_s:.2f} s" if stop_s is not None else ""))
    if still_running:
        print(f"({len(still_running)} load threads had not ended 40 s after the stop)")

    fault_500 = sum(v for counts in tally.status.values() for k, v in counts.items() if k == "500")
    failed = (not up) or over or h_bad or not health or fault_500 or final_health != 200
    print("RESULT: " + ("FAIL" if failed else "PASS")
          + ("" if not fault_500 else f" ({fault_500} replies were 500)"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
