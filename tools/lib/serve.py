#!/usr/bin/env python3
"""Serves a folder of static files on 127.0.0.1 (python3 -m http.server with the right
MIME types for .wasm/.js/.brl/.webmanifest and no caching), and every HTML page with the
site's Content-Security-Policy (docs/web.md, "What the server must send"): embed.html's
frame-ancestors lists the parents its ?origins= allows. Usage: serve.py DIR [PORT]
(PORT 0 = any free port); prints "serving http://127.0.0.1:PORT/" once listening."""
import functools
import http.server
import posixpath
import re
import sys
import urllib.parse

# The policy of every page: only the site's own scripts (and the wasm compiled from its own
# bytes), styles and workers; no inline code, no plugins, no <base>, no form posts.
BASE_POLICY = [
    "default-src 'self'",
    "script-src 'self' 'wasm-unsafe-eval'",
    "style-src 'self'",
    "img-src 'self' data:",  # data: for SDL's cursor images
    "worker-src 'self'",
    "object-src 'none'",
    "base-uri 'none'",
    "form-action 'none'",
]
# Per page: what it fetches besides the site (connect-src) and who may frame it.
#   embed.html: ?model= may name another site's file (that site must allow it by CORS);
#   embed-example.html: it reads back the blob: URL of an export it made.
CONNECT = {"embed.html": "'self' https: http:", "embed-example.html": "'self' blob:"}

# One origin, nothing more: http(s)://host[:port] with a DNS name, IPv4 or [IPv6] host (the
# same rule as web/bricklayer-embed.js). Anything else in ?origins= is dropped.
ORIGIN = re.compile(
    r"(https?)://("
    r"\[[0-9a-f:.]*:[0-9a-f:.]*\]"
    r"|[a-z0-9](?:[a-z0-9-]{0,61}[a-z0-9])?(?:\.[a-z0-9](?:[a-z0-9-]{0,61}[a-z0-9])?)*"
    r")(?::([0-9]{1,5}))?",
    re.IGNORECASE,
)


def allowed_origins(query):
    """The valid origins of ?origins=a,b (lower case, in order, no repeats)."""
    out = []
    for value in urllib.parse.parse_qs(query).get("origins", []):
        for text in value.split(","):
            m = ORIGIN.fullmatch(text.strip())
            if not m or (m.group(3) and not 0 < int(m.group(3)) < 65536):
                continue
            origin = m.group(0).lower()
            if origin not in out:
                out.append(origin)
    return out


def page_policy(url_path):
    """The Content-Security-Policy header for the page at url_path (path and query)."""
    parts = urllib.parse.urlsplit(url_path)
    name = posixpath.basename(urllib.parse.unquote(parts.path)) or "index.html"
    ancestors = ["'self'"]
    if name == "embed.html":
        ancestors += allowed_origins(parts.query)
    policy = BASE_POLICY + ["connect-src " + CONNECT.get(name, "'self'"), "frame-ancestors " + " ".join(ancestors)]
    return "; ".join(policy)


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".json": "application/json",
        ".webmanifest": "application/manifest+json",
        ".svg": "image/svg+xml",
        ".html": "text/html; charset=utf-8",
        ".brl": "application/octet-stream",
        ".glb": "model/gltf-binary",
        ".gltf": "model/gltf+json",
    }

    def send_header(self, keyword, value):
        if keyword.lower() == "content-type":
            self._content_type = value
        super().send_header(keyword, value)

    def end_headers(self):
        self.send_header("Cache-Control", "no-cache")
        if getattr(self, "_content_type", "").startswith("text/html"):
            self.send_header("Content-Security-Policy", page_policy(self.path))
        self._content_type = ""
        super().end_headers()

    def log_message(self, fmt, *args):  # quiet unless asked
        if "-v" in sys.argv:
            super().log_message(fmt, *args)


def main():
    args = [a for a in sys.argv[1:] if a != "-v"]
    root = args[0] if args else "."
    port = int(args[1]) if len(args) > 1 else 8080
    handler = functools.partial(Handler, directory=root)
    with http.server.ThreadingHTTPServer(("127.0.0.1", port), handler) as httpd:
        print(f"serving http://127.0.0.1:{httpd.server_address[1]}/", flush=True)
        try:
            httpd.serve_forever()
        except KeyboardInterrupt:
            pass


if __name__ == "__main__":
    main()
