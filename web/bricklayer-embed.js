// The embed protocol: a page that shows Bricklayer in an <iframe src="embed.html"> talks to it
// with postMessage (docs/web.md, "Embedding").
//   Requests: {bricklayer: <id>, call: "run"|"load"|"open"|"export"|"exportFiles"|"stats"|"undo"|
//   "redo"|"state", args: [...]}; each gets one reply {bricklayer: <id>, result} (Uint8Arrays are
//   transferred).
//   Events: {bricklayer: "ready", stats}, {bricklayer: "changed", revision, canUndo, canRedo},
//   {bricklayer: "selection", selectionRevision}, {bricklayer: "error", error}.
// Only the parent window may talk to the frame, and only from an allowed origin: the frame's own
// origin, and those listed in ?origins=https://a.example,https://b.example. Messages from anywhere
// else are ignored (and logged); replies and events go to the parent's origin alone, and only if
// it is allowed, so a page that frames the editor uninvited neither drives it nor hears from it.
(function () {
  'use strict';
  const calls = ['run', 'load', 'open', 'export', 'exportFiles', 'exportInBackground', 'stats', 'undo', 'redo', 'state'];
  const parentWindow = window.parent !== window ? window.parent : null;

  const params = new URLSearchParams(location.search);
  const allowed = new Set([location.origin]);
  // One origin, nothing more: http(s)://host[:port] (a DNS name, IPv4 or [IPv6]). The server's
  // frame-ancestors follows the same rule (tools/lib/serve.py), so the parents that may frame
  // the editor and those that may drive it are the same.
  const ORIGIN = /^https?:\/\/(\[[0-9a-f:.]*:[0-9a-f:.]*\]|[a-z0-9]([a-z0-9-]{0,61}[a-z0-9])?(\.[a-z0-9]([a-z0-9-]{0,61}[a-z0-9])?)*)(:[0-9]{1,5})?$/i;
  for (const o of params.getAll('origins').join(',').split(',')) {
    const text = o.trim();
    if (!text) continue;
    let u = null;
    const port = /:([0-9]+)$/.exec(text);
    try { u = ORIGIN.test(text) && (!port || (+port[1] > 0 && +port[1] < 65536)) ? new URL(text) : null; } catch (e) { u = null; }
    if (u && u.origin !== 'null') allowed.add(u.origin);
    else console.warn(`Bricklayer embed: ignoring origins entry '${text}' (not an origin like https://example.com: scheme://host[:port], nothing more)`);
  }
  // The parent's origin, as the browser reports it (Chromium, Safari: ancestorOrigins; else the
  // referrer). Unknown until the parent's first message when neither tells.
  function reportedParentOrigin() {
    if (location.ancestorOrigins && location.ancestorOrigins.length) return location.ancestorOrigins[0];
    try { return document.referrer ? new URL(document.referrer).origin : null; } catch (e) { return null; }
  }
  let parentOrigin = parentWindow ? reportedParentOrigin() : null;
  if (parentOrigin && !allowed.has(parentOrigin)) {
    console.warn(`Bricklayer embed: the page ${parentOrigin} that frames this editor is not allowed ` +
      `(allowed: ${[...allowed].join(', ')}; add it with ?origins=); it gets no events and its messages are ignored`);
  }
  function post(message, transfer) {
    if (parentWindow && parentOrigin && allowed.has(parentOrigin)) parentWindow.postMessage(message, parentOrigin, transfer || []);
  }

  // Events: ready once, then changes of the model and of the selection (the editor's revisions,
  // looked at four times a second: cheap, and quiet when nothing changes).
  let last = null;
  function watch() {
    const st = window.bricklayer.state();
    if (!st.ok) return;
    if (last && st.revision !== last.revision)
      post({ bricklayer: 'changed', revision: st.revision, canUndo: st.canUndo, canRedo: st.canRedo });
    if (last && st.selectionRevision !== last.selectionRevision)
      post({ bricklayer: 'selection', selectionRevision: st.selectionRevision });
    last = st;
  }
  window.bricklayerReady.then((api) => {
    post({ bricklayer: 'ready', stats: api.stats() });
    watch();
    setInterval(watch, 250);
  }, () => {});  // a failed start is told by the 'error' listener below
  window.bricklayer.on('error', (text) => post({ bricklayer: 'error', error: String(text) }));

  // ?model=URL opens that file once the editor is ready. Another site's file only with CORS (the
  // browser's rule) and never above the readers' size cap; a failure is said in the status bar
  // and told to the host as an 'error' event, and the start model stays.
  const MAX_MODEL_BYTES = 512 * 1024 * 1024;  // io::kMaxFileBytes
  // A share link's own model (#model=, web/bricklayer-api.js) comes first.
  const linkModel = new URLSearchParams(location.hash.slice(1)).has('model');
  if (linkModel && params.get('model')) console.warn('Bricklayer embed: ?model= is not opened: the link carries its own model (#model=)');
  const model = linkModel ? null : params.get('model');
  if (model) {
    window.bricklayerReady.then(async () => {
      await window.bricklayer._startOpened;  // after a restored autosave, never under it
      const fail = (why) => {
        const text = `Could not open ${model}: ${why}`;
        console.warn('Bricklayer embed: ' + text);
        window.bricklayer.showMessage(text);
        post({ bricklayer: 'error', error: text });
      };
      let u;
      try { u = new URL(model, location.href); } catch (e) { fail('not a URL'); return; }
      if (u.protocol !== 'https:' && u.protocol !== 'http:') { fail('only http(s) addresses can be opened'); return; }
      let response;
      try {
        response = await fetch(u, { mode: 'cors', credentials: 'same-origin' });
      } catch (e) {
        fail(u.origin === location.origin ? 'the request failed'
          : `${u.origin} does not allow this site to read it (no CORS header), or it is unreachable`);
        return;
      }
      if (!response.ok) { fail(`${response.status} ${response.statusText}`); return; }
      const declared = Number(response.headers.get('Content-Length') || 0);
      if (declared > MAX_MODEL_BYTES) { fail(`the file is larger than ${MAX_MODEL_BYTES >> 20} MiB`); return; }
      // Read it piece by piece, so that a server that sends more than it declared is cut off too.
      const reader = response.body.getReader();
      const pieces = [];
      let size = 0;
      for (;;) {
        const { done, value } = await reader.read();
        if (done) break;
        size += value.length;
        if (size > MAX_MODEL_BYTES) { reader.cancel(); fail(`the file is larger than ${MAX_MODEL_BYTES >> 20} MiB`); return; }
        pieces.push(value);
      }
      const bytes = new Uint8Array(size);
      let at = 0;
      for (const p of pieces) { bytes.set(p, at); at += p.length; }
      window.bricklayer.open(bytes, decodeURIComponent(u.pathname.split('/').pop() || 'model.brl'));
    }, () => {});
  }

  if (!parentWindow) return;  // opened on its own: nobody to talk to
  window.addEventListener('message', async (event) => {
    const msg = event.data;
    if (!msg || typeof msg !== 'object' || msg.bricklayer === undefined || msg.call === undefined) return;
    if (event.source !== parentWindow || !allowed.has(event.origin)) {
      console.warn(`Bricklayer embed: ignored a '${String(msg.call).slice(0, 40)}' message from ` +
        `${event.source === parentWindow ? event.origin : 'a window other than the parent'} (not allowed)`);
      return;
    }
    parentOrigin = event.origin;  // allowed, and the parent's: where replies and events go
    const reply = (result) => {
      const transfer = [];
      const collect = (v) => {
        if (v instanceof Uint8Array) transfer.push(v.buffer);
        else if (Array.isArray(v)) v.forEach((f) => f && f.bytes instanceof Uint8Array && transfer.push(f.bytes.buffer));
      };
      collect(result);
      post({ bricklayer: msg.bricklayer, result }, transfer);
    };
    if (!calls.includes(msg.call)) {
      reply({ ok: false, error: `unknown call '${String(msg.call).slice(0, 40)}' (${calls.join(', ')})` });
      return;
    }
    try {
      await window.bricklayerReady;
    } catch (e) {
      reply({ ok: false, error: String(e.message || e) });
      return;
    }
    const args = Array.isArray(msg.args) ? msg.args : [];
    let result;
    try {
      result = window.bricklayer[msg.call](...args);
      if (result && typeof result.then === 'function') result = await result;  // exportInBackground
    } catch (e) { result = { ok: false, error: String(e.message || e) }; }
    reply(result);
  });
})();
