// The example host page's side of the embed protocol: a call is a message with an id, its reply
// comes back with the same id; events (ready, changed, selection, error) come unasked.
(function () {
  'use strict';
  const frame = document.getElementById('editor');
  const log = (text) => {
    const el = document.getElementById('log');
    el.textContent += text + '\n';
    el.scrollTop = el.scrollHeight;
  };
  // The editor's own site: this page sits in its web/ folder. A host elsewhere would use the
  // editor's address and list itself in ?origins=.
  const editorUrl = new URL('../embed.html', location.href);
  editorUrl.searchParams.set('model', 'examples/chair.brl');
  if (editorUrl.origin !== location.origin) editorUrl.searchParams.set('origins', location.origin);
  const editorOrigin = editorUrl.origin;

  let nextId = 1;
  const pending = new Map();
  function call(name, ...args) {
    return new Promise((resolve) => {
      const id = nextId++;
      pending.set(id, resolve);
      frame.contentWindow.postMessage({ bricklayer: id, call: name, args }, editorOrigin);
    });
  }
  window.addEventListener('message', (e) => {
    if (e.origin !== editorOrigin || e.source !== frame.contentWindow) return;  // only our editor
    const m = e.data;
    if (!m || m.bricklayer === undefined) return;
    if (pending.has(m.bricklayer)) {
      pending.get(m.bricklayer)(m.result);
      pending.delete(m.bricklayer);
    } else if (m.bricklayer === 'ready') {
      log(`ready: ${m.stats.cubes} cubes`);
      for (const b of document.querySelectorAll('button')) b.disabled = false;
    } else if (m.bricklayer === 'changed') {
      log(`changed: revision ${m.revision}${m.canUndo ? ' (undo possible)' : ''}`);
    } else if (m.bricklayer === 'selection') {
      log(`selection changed (${m.selectionRevision})`);
    } else if (m.bricklayer === 'error') {
      log(`error: ${m.error}`);
    }
  });
  let x = 0;
  document.getElementById('add').onclick = async () => {
    const r = await call('run', { op: 'addCube', x: 10 + x++, y: 0, z: 0 });
    log(r.ok ? `added a cube: ${r.status || 'ok'}` : `add failed: ${r.error}`);
  };
  document.getElementById('undo').onclick = async () => {
    const r = await call('undo');
    log(r.ok ? 'undone' : `undo: ${r.error}`);
  };
  document.getElementById('stats').onclick = async () => {
    const s = await call('stats');
    log(`stats: ${s.cubes} cubes, ${s.faces} faces, closed ${s.closed}`);
  };
  document.getElementById('glb').onclick = async () => {
    const bytes = await call('export', 'glb');
    if (!(bytes instanceof Uint8Array)) { log(`export failed: ${bytes.error}`); return; }
    const url = URL.createObjectURL(new Blob([bytes], { type: 'model/gltf-binary' }));
    const a = document.getElementById('exported');
    a.innerHTML = '';
    const link = document.createElement('a');
    link.href = url;
    link.download = 'model.glb';
    link.textContent = `model.glb, ${bytes.length.toLocaleString()} bytes`;
    a.append('Exported: ', link);
    log(`exported GLB: ${bytes.length} bytes`);
  };
  frame.src = editorUrl.href;
})();
