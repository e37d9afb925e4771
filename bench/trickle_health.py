# Issue 31, item 4, reproduced: 20 sockets send a header byte every 4 s while a new connection asks /health every
# 0.5 s; then SIGTERM with one such client connected. Prints the worst /health, when the server closed the
# tricklers and how long the exit took. Loopback port 18555. Usage: python3 bench/trickle_health.py build/nctd
import socket,time,subprocess,sys,os,signal
nctd=sys.argv[1]
p=subprocess.Popen([nctd,"serve","--port","18555"],stdout=subprocess.PIPE,stderr=subprocess.STDOUT)
time.sleep(0.5)
req=b"GET /health HTTP/1.1\r\nHost: x\r\nX-Slow: " + b"a"*100
socks=[socket.create_connection(("127.0.0.1",18555)) for _ in range(20)]
worst=0; n=0; t0=time.time(); closed_at=[None]*20
i=0
while time.time()-t0<14:
    if i%8==0:  # a byte every 4 s per socket (the loop ticks every 0.5 s)
        for k,s in enumerate(socks):
            if closed_at[k] is None:
                try: s.send(req[(i//8)%len(req):(i//8)%len(req)+1])
                except OSError: closed_at[k]=time.time()-t0
    for k,s in enumerate(socks):
        if closed_at[k] is None:
            s.setblocking(False)
            try:
                if s.recv(1)==b"": closed_at[k]=time.time()-t0
            except BlockingIOError: pass
            except OSError: closed_at[k]=time.time()-t0
    a=time.time(); h=socket.create_connection(("127.0.0.1",18555)); h.sendall(b"GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"); d=h.recv(1000); h.close(); worst=max(worst,time.time()-a); n+=1
    time.sleep(0.5); i+=1
print("health checks", n, "worst ms %.1f"%(worst*1000))
print("tricklers closed by the server at s:", sorted(round(c,1) for c in closed_at if c is not None), "still open:", sum(c is None for c in closed_at))
# SIGTERM with one trickler connected
s=socket.create_connection(("127.0.0.1",18555)); s.send(b"GET /health HTTP/1.1\r\n")
time.sleep(0.3)
a=time.time(); p.send_signal(signal.SIGTERM); p.wait(); print("SIGTERM with one trickler connected: exit %d after %.2f s"%(p.returncode, time.time()-a))
