// The autosave's storage, a Web Worker: it joins the pieces of a BRL file into one Blob and keeps
// it in IndexedDB, so that the main thread only hands over each piece (a transfer, no copy).
// Joining 3 MB into a Blob costs 15-30 ms in Chromium: a held frame on the main thread.
// Messages in:  {op: 'get'}                       -> {op: 'got', record: {bytes: ArrayBuffer, document, time} | null}
//               {op: 'piece', bytes: ArrayBuffer, size} the file's next piece, in the first `size`
//                                                    bytes -> {op: 'buffer', bytes} (to reuse)
//               {op: 'commit', document, time, revision} -> {op: 'saved', revision, bytes}
//               {op: 'discard'}                      forget the pieces of an unfinished file
//               {op: 'delete'}                       forget the saved file (the work was saved)
// Any failure answers {op: 'failed', error}.
'use strict';

function store(mode, fn) {
  return new Promise(function (resolve, reject) {
    const open = indexedDB.open('bricklayer', 1);
    open.onupgradeneeded = function () { open.result.createObjectStore('autosave'); };
    open.onerror = function () { reject(open.error); };
    open.onsuccess = function () {
      const db = open.result;
      const tx = db.transaction('autosave', mode);
      const req = fn(tx.objectStore('autosave'));
      tx.oncomplete = function () { db.close(); resolve(req && req.result); };
      tx.onerror = tx.onabort = function () { db.close(); reject(tx.error); };
    };
  });
}

function failed(e) { postMessage({ op: 'failed', error: String((e && e.message) || e) }); }

let pieces = [];
// One request at a time, in order: a delete after a save must not overtake it.
let queue = Promise.resolve();
function then(fn) { queue = queue.then(fn).catch(failed); }

onmessage = function (e) {
  const m = e.data || {};
  if (m.op === 'piece') {
    // The bytes into a Blob of their own, and the buffer back to the page for the next piece.
    pieces.push(new Blob([new Uint8Array(m.bytes, 0, m.size)]));
    postMessage({ op: 'buffer', bytes: m.bytes }, [m.bytes]);
  } else if (m.op === 'discard') {
    pieces = [];
  } else if (m.op === 'commit') {
    const file = new Blob(pieces);
    pieces = [];
    const record = { bytes: file, document: m.document || 'untitled', time: m.time };
    then(function () {
      return store('readwrite', function (s) { return s.put(record, 'current'); }).then(function () {
        postMessage({ op: 'saved', revision: m.revision, bytes: file.size });
      });
    });
  } else if (m.op === 'delete') {
    then(function () { return store('readwrite', function (s) { return s.delete('current'); }); });
  } else if (m.op === 'get') {
    then(function () {
      return store('readonly', function (s) { return s.get('current'); }).then(function (saved) {
        if (!saved) return postMessage({ op: 'got', record: null });
        // A Blob of the file's pieces (older records hold the bytes themselves).
        const bytes = saved.bytes instanceof Blob ? saved.bytes.arrayBuffer()
          : Promise.resolve(saved.bytes instanceof Uint8Array ? saved.bytes.slice().buffer : null);
        return bytes.then(function (b) {
          const record = b ? { bytes: b, document: saved.document, time: saved.time } : null;
          postMessage({ op: 'got', record: record }, b ? [b] : []);
        });
      });
    });
  }
};
