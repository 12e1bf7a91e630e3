"""A run of free UDP ports on loopback, for the testbed's script tests."""
import socket


def free_base(size, first=31000):
    """The first port of `size` consecutive ports that are free now (bound and released)."""
    for base in range(first, 60000, 97):
        sockets = []
        try:
            for k in range(size):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sockets.append(s)
                s.bind(("127.0.0.1", base + k))
            return base
        except OSError:
            pass
        finally:
            for s in sockets:
                s.close()
    raise SystemExit("no free ports")
