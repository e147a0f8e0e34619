// The export worker: writes one export job away from the page's main thread, in a wasm of its
// own (bricklayer-export.js/.wasm: the core and the writers, src/app/web/export_worker.cpp).
// The page packs the job (Session::exportJob, packExportJob) and reads the files from here;
// cancelling is terminating this worker. web/bricklayer-api.js starts one per export.
// Messages in:  {op: 'run', job: ArrayBuffer}
// Messages out: {op: 'progress', stage, fraction}   as the job goes (fraction 0..1 of the stage)
//               {op: 'done', files: [{name, bytes: ArrayBuffer}]}
//               {op: 'failed', error}
'use strict';

importScripts('../bricklayer-export.js');

onmessage = function (e) {
  const m = e.data || {};
  if (m.op !== 'run' || !(m.job instanceof ArrayBuffer)) return;
  BricklayerExport({
    locateFile: function (file) { return new URL('../' + file, self.location.href).href; },
    onJobProgress: function (stage, fraction) { postMessage({ op: 'progress', stage: stage, fraction: fraction }); },
  }).then(function (M) {
    const job = new Uint8Array(m.job);
    const at = M._malloc(job.length);
    if (!at) throw new Error('out of memory for the job');
    M.HEAPU8.set(job, at);
    const ok = M._bl_job_run(at, job.length);
    M._free(at);
    if (!ok) {
      postMessage({ op: 'failed', error: M.UTF8ToString(M._bl_job_error()) });
      return;
    }
    const files = [];
    for (let i = 0; i < M._bl_job_file_count(); ++i) {
      const data = M._bl_job_file_data(i), size = M._bl_job_file_size(i);
      files.push({ name: M.UTF8ToString(M._bl_job_file_name(i)), bytes: M.HEAPU8.slice(data, data + size).buffer });
    }
    M._bl_job_clear();
    postMessage({ op: 'done', files: files }, files.map(function (f) { return f.bytes; }));
  }).catch(function (err) {
    // A wasm that ran out of memory, or one that did not load.
    postMessage({ op: 'failed', error: String((err && err.message) || err) });
  });
};
