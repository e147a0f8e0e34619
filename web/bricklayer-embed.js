// The embed protocol: a page that shows Bricklayer in an <iframe src="embed.html"> talks to it
// with postMessage. Requests: {bricklayer: <id>, call: "run"|"load"|"open"|"export"|"exportFiles"|
// "stats"|"undo"|"redo", args: [...]}; each gets one reply {bricklayer: <id>, result} (Uint8Arrays
// are transferred). When the editor is ready the frame posts {bricklayer: "ready", stats}; if it
// cannot start, {bricklayer: "error", error}. Replies go to the origin that asked.
(function () {
  'use strict';
  const calls = ['run', 'load', 'open', 'export', 'exportFiles', 'stats', 'undo', 'redo'];
  const parentWindow = window.parent !== window ? window.parent : null;

  window.bricklayerReady.then(
    (api) => { if (parentWindow) parentWindow.postMessage({ bricklayer: 'ready', stats: api.stats() }, '*'); },
    (e) => { if (parentWindow) parentWindow.postMessage({ bricklayer: 'error', error: String(e.message || e) }, '*'); });

  window.addEventListener('message', async (event) => {
    const msg = event.data;
    if (!msg || typeof msg !== 'object' || msg.bricklayer === undefined || msg.call === undefined) return;
    const reply = (result) => {
      const transfer = [];
      const collect = (v) => {
        if (v instanceof Uint8Array) transfer.push(v.buffer);
        else if (Array.isArray(v)) v.forEach((f) => f && f.bytes instanceof Uint8Array && transfer.push(f.bytes.buffer));
      };
      collect(result);
      event.source.postMessage({ bricklayer: msg.bricklayer, result }, event.origin === 'null' ? '*' : event.origin, transfer);
    };
    if (!calls.includes(msg.call)) {
      reply({ ok: false, error: `unknown call '${msg.call}' (${calls.join(', ')})` });
      return;
    }
    try {
      await window.bricklayerReady;
    } catch (e) {
      reply({ ok: false, error: String(e.message || e) });
      return;
    }
    const args = Array.isArray(msg.args) ? msg.args : [];
    reply(window.bricklayer[msg.call](...args));
  });
})();
