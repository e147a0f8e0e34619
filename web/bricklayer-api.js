// Bricklayer's JavaScript API: window.bricklayer and window.bricklayerReady.
// Load this before bricklayer.js (the Emscripten output); it sets up window.Module.
// Every call returns a result and never throws: failures are {ok: false, error: "..."}.
// Documented in docs/web.md.
(function () {
  'use strict';

  const Module = (window.Module = window.Module || {});
  // Files beside this one (the autosave worker) are found from its own address, whatever page loads it.
  const apiScriptUrl = (document.currentScript && document.currentScript.src) || location.href;
  if (!Module.canvas) Module.canvas = document.getElementById('canvas');
  Module.print = Module.print || function (text) { console.log(text); };
  // Emscripten's stderr is diagnostics, not page errors, except a failed check of Dear ImGui
  // (src/ui/imgui_config.h), which stops the editor: its text names the cause.
  const recentStderr = [];
  Module.printErr = Module.printErr || function (text) {
    recentStderr.push(String(text));
    if (recentStderr.length > 8) recentStderr.shift();
    if (/check failed/.test(text)) console.error(text);
    else console.warn(text);
  };

  let resolveReady, rejectReady;
  const ready = new Promise(function (resolve, reject) { resolveReady = resolve; rejectReady = reject; });
  let isReady = false;
  const listeners = { status: [], error: [] };

  function emit(kind, value) {
    for (const fn of listeners[kind]) { try { fn(value); } catch (e) { console.warn(e); } }
  }

  function err(message) { return { ok: false, error: String(message) }; }

  // Set when the editor stopped (an abort or a crash of the wasm): nothing calls into it again.
  let stoppedReason = null;
  function notReady() {
    if (stoppedReason) return err('the editor stopped (' + stoppedReason + '); reload the page');
    return Module.calledRun ? null : err('the editor is still loading (await window.bricklayerReady)');
  }

  // The editor cannot go on: say so in plain words over the canvas ('error' listeners, the page's
  // overlay), stop the autosave (memory may be corrupt: the last good copy stays) and refuse
  // further calls. Unsaved work up to the last autosave (every 2 s) comes back after a reload.
  function stop(reason) {
    if (stoppedReason) return;
    // The cause: a failed check on stderr names it best; abort() itself says little.
    let cause = String(reason || '').replace(/^Aborted\((.*)\)$/s, '$1').trim();
    if (/^(native code called abort\(\))?$/.test(cause)) cause = '';
    const check = recentStderr.filter(function (l) { return /check failed/.test(l); }).pop();
    if (check && cause.indexOf(check) < 0) cause = check + (cause ? ' - ' + cause : '');
    stoppedReason = cause || 'unknown error';
    const message = 'Bricklayer stopped: ' + stoppedReason + '. Reload to get your work back.';
    api._metrics.stopped = message;
    emit('error', message);
    rejectReady(new Error(message));
  }

  // ---- memory helpers: strings and bytes go through malloc'd buffers (no stack limits) ----
  function withString(str, fn) {
    const len = Module.lengthBytesUTF8(str) + 1;
    const ptr = Module._malloc(len);
    if (!ptr) throw new Error('out of memory');
    try {
      Module.stringToUTF8(str, ptr, len);
      return fn(ptr);
    } finally {
      Module._free(ptr);
    }
  }

  // A file's bytes into the editor's buffer for them (bl_file_buffer), for bl_load or
  // bl_file_picked to take: one copy of a big file in the wasm heap, not two.
  function toFileBuffer(bytes) {
    const ptr = Module._bl_file_buffer(bytes.length);
    if (!ptr && bytes.length) throw new Error('out of memory');
    Module.HEAPU8.set(bytes, ptr);  // HEAPU8 read after the call: the heap may have grown
  }

  // Takes a malloc'd JSON string from C, frees it, parses it.
  function takeJson(ptr) {
    if (!ptr) return err('no result (out of memory?)');
    let text;
    try {
      text = Module.UTF8ToString(ptr);
    } finally {
      Module._bl_free(ptr);
    }
    return JSON.parse(text);
  }

  function guarded(fn) {
    return function () {
      const nr = notReady();
      if (nr) return nr;
      try {
        return fn.apply(null, arguments);
      } catch (e) {
        return err(e && e.message ? e.message : e);
      }
    };
  }

  function toBytes(data) {
    if (data instanceof Uint8Array) return data;
    if (data instanceof ArrayBuffer) return new Uint8Array(data);
    if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    if (typeof data === 'string') return new TextEncoder().encode(data);
    if (Array.isArray(data)) return Uint8Array.from(data);
    return null;
  }

  function optionsText(options) {
    if (options === undefined || options === null) return '{}';
    return typeof options === 'string' ? options : JSON.stringify(options);
  }

  const exportFiles = guarded(function (format, options) {
    if (typeof format !== 'string' || !format) return err('export needs a format: glb, gltf, obj, stl, stl-ascii, 3mf or brl');
    const result = withString(format, function (fp) {
      return withString(optionsText(options), function (op) { return takeJson(Module._bl_export(fp, op)); });
    });
    if (!result.ok) return result;
    try {
      return result.files.map(function (f, i) {
        const ptr = Module._bl_export_data(i);
        const size = Module._bl_export_size(i);
        return { name: f.name, bytes: Module.HEAPU8.slice(ptr, ptr + size) };
      });
    } finally {
      Module._bl_export_release();
    }
  });

  // The job of an export (the same format and options) for the export worker, or {ok:false,error}.
  const exportJobBytes = guarded(function (format, options) {
    if (typeof format !== 'string' || !format) return err('export needs a format: glb, gltf, obj, stl, stl-ascii, 3mf or brl');
    const result = withString(format, function (fp) {
      return withString(optionsText(options), function (op) { return takeJson(Module._bl_export_job(fp, op)); });
    });
    if (!result.ok) return result;
    try {
      const ptr = Module._bl_export_data(0);
      return Module.HEAPU8.slice(ptr, ptr + result.size);
    } finally {
      Module._bl_export_release();
    }
  });

  // ---- unsaved changes: the revision when the model was last opened or saved as .brl ----
  let savedRevision = null;
  function revision() {
    try { return takeJson(Module._bl_state()).revision; } catch (e) { return null; }
  }
  // Runs fn; if it replaced the model (an open), the new model counts as saved.
  function opening(fn) {
    const before = revision();
    const result = fn();
    const after = revision();
    if (after !== before) savedRevision = after;
    return result;
  }

  // A file from the picker (fromPicker=1) or a drop (0) -> C++ (bl_file_picked).
  function deliverFile(bytes, name, fromPicker) {
    const nr = notReady();
    if (nr) return nr;
    opening(function () {
      toFileBuffer(bytes);
      withString(name, function (np) { Module._bl_file_picked(np, fromPicker ? 1 : 0); });
    });
    return { ok: true };
  }

  // A file the user dropped or picked. A big one says so over the page first and opens two frames
  // later, once that is painted: reading it holds the main thread for a while, but the spinner turns
  // on the compositor and the page says what it is doing. (The surface is then built over frames
  // with its own progress bar.)
  const BIG_FILE_BYTES = 4 << 20;
  function deliverUserFile(bytes, name, fromPicker) {
    const overlay = document.getElementById('overlay'), status = document.getElementById('status');
    if (bytes.length < BIG_FILE_BYTES || !overlay || !status || !isReady) return deliverFile(bytes, name, fromPicker);
    status.textContent = 'Opening ' + name + ' (' + Math.round(bytes.length / 1048576) + ' MB)…';
    overlay.classList.add('opening');
    overlay.classList.remove('hidden');
    requestAnimationFrame(function () {
      requestAnimationFrame(function () {
        try {
          deliverFile(bytes, name, fromPicker);
        } finally {
          overlay.classList.add('hidden');
          overlay.classList.remove('opening');
        }
      });
    });
    return { ok: true };
  }

  const api = {
    // run({op: "addCube", x: 0, y: 0, z: 0}) or run('{"op":"undo"}') -> result object.
    run: guarded(function (command) {
      const text = typeof command === 'string' ? command : JSON.stringify(command);
      if (text === undefined) return err('run needs a command object or JSON string');
      return withString(text, function (p) { return takeJson(Module._bl_run(p)); });
    }),
    // load(Uint8Array, "model.brl") -> {ok:true,...} or {ok:false,error}; on error the model is unchanged.
    load: guarded(function (bytes, filename) {
      const data = toBytes(bytes);
      if (!data) return err('load needs the file contents as a Uint8Array');
      if (typeof filename !== 'string' || !filename) return err('load needs a file name (its extension names the format)');
      return opening(function () {
        toFileBuffer(data);
        return withString(filename, function (np) { return takeJson(Module._bl_load(np)); });
      });
    }),
    // export("glb", {scale: 1, unit: "mm", up: "z", linearColours: false, selection: false, subdiv: -1, baseName})
    // -> Uint8Array of the main file, or {ok:false,error} (unset options: the format's defaults).
    export: function (format, options) {
      const files = exportFiles(format, options);
      return Array.isArray(files) ? files[0].bytes : files;
    },
    // exportInBackground("glb", options, onProgress(stage, fraction)) -> a Promise of the files
    // of exportFiles(), written by the export worker: the page is not held while a big model is
    // subdivided and written. Rejected with the reason (one export at a time).
    exportInBackground: function (format, options, onProgress) {
      const job = exportJobBytes(format, options);
      if (!(job instanceof Uint8Array)) return Promise.reject(new Error(job.error));
      return runExportJob(job, typeof onProgress === 'function' ? onProgress : null);
    },
    // exportFiles("obj") -> [{name: "model.obj", bytes}, {name: "model.mtl", bytes}], or {ok:false,error}.
    exportFiles: exportFiles,
    // Saves an export as browser downloads (what File > Export does).
    download: function (format, options) {
      const files = exportFiles(format, options);
      if (!Array.isArray(files)) return files;
      for (const f of files) saveDownload(f.name, f.bytes);
      return { ok: true, files: files.map(function (f) { return f.name; }) };
    },
    // The editor's File > Export of a big model hands its job here (src/app/web/browser_files.cpp):
    // the export worker writes it, the files are downloaded, the status bar says so.
    _startUiExport: function (job) {
      const tell = function (fn, text, n) { try { withString(text, function (p) { fn(p, n); }); } catch (e) { /* stopped */ } };
      runExportJob(job, function (stage, fraction) { tell(Module._bl_background_export_progress, stage, fraction); })
        .then(function (files) {
          for (const f of files) saveDownload(f.name, f.bytes);
          tell(Module._bl_background_export_done, 'Saved ' + files.map(function (f) { return f.name; }).join(', '), 0);
        }, function (e) {
          if (!e.cancelled) tell(Module._bl_background_export_done, 'Export: ' + (e.message || e), 1);
        });
    },
    _cancelUiExport: function () { cancelExportJob(); },
    // Tests: takes the export worker's messages (progress, the end) one per `ms`, so that a test
    // sees a job under way on any machine (like _setBuildStepCap for the surface).
    _setExportHold: function (ms) { exportHoldMs = Math.max(0, Number(ms) || 0); },
    // The fields of `bricklayer-cli info`: cubes, vertices, edges, faces, triangles, shells,
    // closed, manifold, oriented, volume, bbox.
    stats: guarded(function () { return takeJson(Module._bl_stats()); }),
    undo: guarded(function () { return takeJson(Module._bl_undo()); }),
    // {ok, revision, canUndo, canRedo, undoLabel, redoLabel, document}
    state: guarded(function () { return takeJson(Module._bl_state()); }),
    // true when the model changed since it was opened or last saved as .brl (the page then asks
    // before it is closed).
    unsavedChanges: function () {
      if (!isReady || stoppedReason) return false;  // after a stop the autosave holds the work
      const r = revision();
      return r !== null && savedRevision !== null && r !== savedRevision;
    },
    redo: guarded(function () { return takeJson(Module._bl_redo()); }),
    // Opens a file from bytes exactly like a dropped file (through the app's open handler).
    open: function (bytes, filename) {
      const data = toBytes(bytes);
      if (!data) return err('open needs the file contents as a Uint8Array');
      try { return deliverFile(data, String(filename || ''), false); } catch (e) { return err(e.message || e); }
    },
    // The size of the controls: 'auto' (finger-sized, 44 px, where the main pointer is coarse),
    // 'mouse' or 'finger' (View > Control size).
    setControlSize: guarded(function (kind) {
      const k = { auto: 0, mouse: 1, finger: 2 }[kind];
      if (k === undefined) return err("setControlSize takes 'auto', 'mouse' or 'finger'");
      Module._bl_set_control_size(k);
      return { ok: true };
    }),
    // Shows a line in the editor's status bar (an embedding page's own notices).
    showMessage: guarded(function (text) {
      withString(String(text), function (p) { Module._bl_show_message(p); });
      return { ok: true };
    }),
    // A link that opens this model (it travels in the link): a Promise of {ok: true, url, size}
    // or {ok: false, error} ({tooBig: true, size, limit} when the model does not fit).
    shareLink: function () { return shareLink().catch(function (e) { return err(e.message || e); }); },
    // File > Copy link: shareLink() into the clipboard, said in the status bar. A Promise of
    // {ok: true, url, size} or {ok: false, error} (when the clipboard is refused, also the url,
    // which the page then shows to copy by hand).
    copyLink: function () { return copyLink().catch(function (e) { return err(e.message || e); }); },
    // Subscribe to 'status' (loading text) or 'error' (fatal: abort, no WebGL2).
    on: function (kind, fn) { if (listeners[kind]) listeners[kind].push(fn); return api; },
    get ready() { return isReady; },
    // ---- for tests ----
    // [{id, x, y, w, h}]: ImGui widgets of the last frame, CSS pixels from the canvas' top-left.
    _widgetRects: guarded(function () { return takeJson(Module._bl_widget_rects()); }),
    // The text field a tap at (x, y) reaches, or null (none under a menu, list or dialog).
    _fieldAt: guarded(function (x, y) { return takeJson(Module._bl_field_at(x, y))[0] || null; }),
    // The page's text field over an editor field typed `text` (web/bricklayer-keyboard.js); end:
    // 0 still typing, 1 the field was left, 2 Enter.
    _fieldEdit: guarded(function (id, text, end) {
      const how = end === 2 ? 2 : end ? 1 : 0;
      withString(String(id), function (ip) {
        withString(String(text), function (tp) { Module._bl_field_edit(ip, tp, how); });
      });
    }),
    // Tests: at most `ms` of surface building per frame (0: the default), to press Cancel in time.
    _setBuildStepCap: guarded(function (ms) { Module._bl_set_build_step_cap(ms); }),
    // Tests: how long the editor draws on after the last input (ms; default 150, -1 restores it).
    _setSettle: guarded(function (ms) { Module._bl_set_settle_ms(Number(ms)); }),
    // The app's debug JSON (camera, viewport, status) + {jsApi: {status, ready}}.
    _debug: guarded(function () { return takeJson(Module._bl_debug()); }),
    // Tests: the GPU's copy of the post-processing mesh against a whole upload ({corners, wrong}).
    _checkView: guarded(function () { return takeJson(Module._bl_check_view()); }),
    _status: guarded(function () { return takeJson(Module._bl_status()).status; }),
    _markSaved: function () { const r = revision(); if (r !== null) savedRevision = r; autosave(); },
    _deliverFile: function (bytes, name, fromPicker) {
      try { return deliverFile(bytes, name, fromPicker); } catch (e) { return err(e.message || e); }
    },
    // The drop and the file picker: big files say "Opening ..." first (deliverUserFile).
    _deliverUserFile: function (bytes, name, fromPicker) {
      try { return deliverUserFile(bytes, name, fromPicker); } catch (e) { return err(e.message || e); }
    },
    _metrics: {},
    // The page calls this when the editor cannot start (e.g. no WebGL2): ready rejects.
    _fail: function (message) {
      emit('error', message);
      rejectReady(new Error(message));
    },
  };
  window.bricklayer = api;
  window.bricklayerReady = ready;

  // A file handed to the user: a download (works without a user gesture).
  function saveDownload(name, bytes) {
    const url = URL.createObjectURL(new Blob([bytes]));
    const a = document.createElement('a');
    a.href = url; a.download = name; a.style.display = 'none';
    document.body.appendChild(a); a.click();
    setTimeout(function () { URL.revokeObjectURL(url); a.remove(); }, 30000);
  }

  // ---- exports in the background: one export worker (web/bricklayer-export-worker.js) per job,
  // terminated when the job ends or is cancelled. runExportJob(job bytes, onProgress(stage,
  // fraction)) -> Promise of [{name, bytes: Uint8Array}]; a cancel rejects it with e.cancelled.
  let exportJob = null;  // {worker, reject}
  let exportHoldMs = 0;  // tests: each message of the worker is taken this long after the last
  function runExportJob(job, onProgress) {
    if (exportJob) return Promise.reject(new Error('an export is being written'));
    return new Promise(function (resolve, reject) {
      let worker;
      try { worker = new Worker(new URL('bricklayer-export-worker.js', apiScriptUrl)); } catch (e) {
        reject(new Error('the export worker cannot start here (' + (e.message || e) + ')'));
        return;
      }
      const end = function () { terminateExportWorker(worker); exportJob = null; };
      api._metrics.exportWorkers = (api._metrics.exportWorkers || 0) + 1;
      exportJob = { worker: worker, reject: reject };
      // Tests replay the worker's messages one per exportHoldMs (the worker itself is not slowed).
      const queue = [];
      let releasing = null;
      const release = function () {
        releasing = null;
        if (!queue.length || exportJob === null || exportJob.worker !== worker) return;
        handle(queue.shift());
        if (queue.length) releasing = setTimeout(release, exportHoldMs);
      };
      worker.onmessage = function (e) {
        if (!exportHoldMs) { handle(e); return; }
        queue.push(e);
        if (!releasing) releasing = setTimeout(release, exportHoldMs);
      };
      const handle = function (e) {
        const m = e.data || {};
        if (m.op === 'progress') {
          if (onProgress) onProgress(String(m.stage), Number(m.fraction));
        } else if (m.op === 'done') {
          end();
          resolve(m.files.map(function (f) { return { name: f.name, bytes: new Uint8Array(f.bytes) }; }));
        } else if (m.op === 'failed') {
          end();
          reject(new Error(m.error));
        }
      };
      worker.onerror = function (e) {
        e.preventDefault();
        end();
        reject(new Error('the export worker failed (' + (e.message || 'it did not load') + ')'));
      };
      worker.postMessage({ op: 'run', job: job.buffer }, [job.buffer]);
    });
  }
  // A terminated worker posts nothing more (tests: _metrics.exportWorkers counts the live ones).
  function terminateExportWorker(worker) {
    worker.terminate();
    api._metrics.exportWorkers -= 1;
  }
  function cancelExportJob() {
    if (!exportJob) return;
    const job = exportJob;
    terminateExportWorker(job.worker);
    exportJob = null;
    const e = new Error('cancelled');
    e.cancelled = true;
    job.reject(e);
  }

  // ---- start-up: ready = runtime up, main() ran (installJsApi), first frame drawn ----
  Module.setStatus = function (text) { emit('status', text); };
  Module.onAbort = function (what) { stop(what); };
  // A trap of the wasm (memory access out of bounds, unreachable, ...) thrown out of the main
  // loop: the app draws no more frames.
  window.addEventListener('error', function (e) {
    const error = e.error;
    const isWasm = (typeof WebAssembly !== 'undefined' && error instanceof WebAssembly.RuntimeError) ||
      /^(RuntimeError|Aborted)/.test(String(e.message || '').replace(/^Uncaught /, ''));
    if (isWasm) stop(error && error.message ? error.message : e.message);
  });
  const userInit = Module.onRuntimeInitialized;
  Module.onRuntimeInitialized = function () {
    api._metrics.runtimeReadyMs = Math.round(performance.now());  // wasm compiled + instantiated
    if (userInit) userInit();
  };
  Module.postRun = [].concat(Module.postRun || []);
  Module.postRun.push(function () {
    api._metrics.mainDoneMs = Math.round(performance.now());  // main(): app + model ready
    let frames = 0;
    function tick(frameStart) {
      frames++;
      let jsApiReady = false;
      try { jsApiReady = !!takeJson(Module._bl_debug()).jsApi.ready; } catch (e) { jsApiReady = false; }
      // The main loop runs in a requestAnimationFrame callback registered before this one: at
      // the first tick the app has issued its first frame; the second animation frame starts
      // (frameStart) once that frame is on screen.
      if (frames === 1) api._metrics.firstFrameIssuedMs = Math.round(performance.now());
      if ((jsApiReady && frames >= 2) || frames > 600) {
        isReady = true;
        savedRevision = revision();
        api._metrics.startupMs = Math.round(Math.min(frameStart || performance.now(), performance.now()));
        api._metrics.jsApiReady = jsApiReady;
        resolveReady(api);
        return;
      }
      requestAnimationFrame(tick);
    }
    requestAnimationFrame(tick);
  });

  // ---- a lost WebGL context (GPU reset, driver update, too many tabs) cannot be rebuilt by the
  // app: say so instead of showing a frozen picture.
  if (Module.canvas) {
    Module.canvas.addEventListener('webglcontextlost', function (e) {
      e.preventDefault();
      emit('error', 'The graphics context was lost (GPU reset or low memory). Reload the page to continue.');
    });
  }

  // ---- an idle editor's main loop sleeps (no tick per animation frame: src/app/web/js_api.h).
  // Whatever SDL listens to wakes it; SDL then finds the event in its queue. Capture listeners on
  // the window see every event before SDL's own handlers take it.
  // Not before the runtime is up (the wasm instantiated, main running): Module._bl_wake exists
  // from the start but throws until then, and the canvas's ResizeObserver fires as the page lays
  // out.
  const wakeMainLoop = function () { if (Module.calledRun && Module._bl_wake) Module._bl_wake(); };
  ['keydown', 'keyup', 'keypress', 'mousedown', 'mouseup', 'mousemove', 'wheel', 'touchstart', 'touchmove', 'touchend',
    'touchcancel', 'pointerdown', 'pointermove', 'pointerup', 'pointercancel', 'focus', 'blur', 'resize', 'paste',
    'dragenter', 'dragover', 'drop'].forEach(function (type) {
    window.addEventListener(type, wakeMainLoop, { capture: true, passive: true });
  });
  document.addEventListener('visibilitychange', wakeMainLoop);
  if (window.ResizeObserver && Module.canvas) new ResizeObserver(wakeMainLoop).observe(Module.canvas);

  // ---- the editor's Ctrl shortcuts are not the browser's (Ctrl+S would save the page, Ctrl+O open
  // a file, Ctrl+A select the page text). SDL still sees the key: only the default is prevented.
  // Ctrl+C/V/X (clipboard) and keys typed into the host page's own fields are left alone.
  const editorKeys = new Set(['a', 'b', 'd', 'e', 'f', 'g', 'h', 'i', 'k', 'l', 'o', 'p', 'r', 's', 'u', 'y', 'z']);
  window.addEventListener('keydown', function (e) {
    if (!(e.ctrlKey || e.metaKey) || e.altKey || !e.key || !editorKeys.has(e.key.toLowerCase())) return;
    const t = e.target;
    if (t && t !== document.body && t !== document.documentElement && t !== Module.canvas && t !== window) return;
    if (e.key.toLowerCase() === 'r' && !isReady) return;  // reload while loading stays possible
    e.preventDefault();
  }, true);

  // ---- autosave: unsaved work goes to IndexedDB every few seconds and comes back at the next start
  // (as one undoable step: Ctrl+Z returns to the start model). Saving as .brl clears it. The file
  // is written here a slice per frame and stored by a worker (web/bricklayer-autosave.js).
  const AUTOSAVE_MS = 2000;
  const AUTOSAVE_SLICE_MS = 1.0;  // the file is written a slice per frame: never a long hold,
  const AUTOSAVE_SLICE_BYTES = 128 << 10;  // and each slice's piece is small enough to copy out at once
  let store = null;  // the worker; null where workers or IndexedDB are missing: no autosave
  let storeGot = null;  // resolves the pending 'get'
  const freeBuffers = [];  // the autosave's pieces' buffers, back from the worker
  function openStore() {
    if (!window.Worker || !window.indexedDB) return;
    try { store = new Worker(new URL('bricklayer-autosave.js', apiScriptUrl)); } catch (e) { store = null; return; }
    store.onmessage = function (e) {
      const m = e.data || {};
      if (m.op === 'got' || m.op === 'failed') {
        if (storeGot) { const got = storeGot; storeGot = null; got(m.op === 'got' ? m.record : null); }
        if (m.op === 'failed') console.warn('autosave: ' + m.error);
      } else if (m.op === 'buffer') {
        if (freeBuffers.length < 8) freeBuffers.push(m.bytes);
      } else if (m.op === 'saved' && api._metrics.autosave && api._metrics.autosave.revision === m.revision) {
        api._metrics.autosave.stored = true;
      }
    };
    store.onerror = function (e) {  // no worker (a missing file, a strict page): no autosave
      console.warn('autosave worker: ' + (e.message || e));
      store = null;
      if (storeGot) { const got = storeGot; storeGot = null; got(null); }
    };
  }
  function stored() {
    if (!store) return Promise.resolve(null);
    return new Promise(function (resolve) { storeGot = resolve; store.postMessage({ op: 'get' }); });
  }
  function forgetStored() { if (store) store.postMessage({ op: 'delete' }); }
  let autosavedRevision = null;
  let autosaveJob = null;  // the file being written: {revision, document, steps, longestMs, totalMs}
  function autosave() {
    if (!isReady || stoppedReason || autosaveJob || !store) return;
    let st;
    try { st = takeJson(Module._bl_state()); } catch (e) { return; }
    if (!st.ok) return;
    if (!api.unsavedChanges()) {
      if (autosavedRevision !== null) {
        autosavedRevision = null;
        forgetStored();
      }
      return;
    }
    if (st.revision === autosavedRevision) return;
    let begun;
    const t0 = performance.now();
    try { begun = takeJson(Module._bl_autosave_begin()); } catch (e) { return; }
    const beginMs = performance.now() - t0;
    if (!begun.ok) return;
    autosaveJob = { revision: begun.revision, document: begun.document, steps: 1, longestMs: beginMs, totalMs: beginMs,
      beginMs: beginMs, bytes: 0, slices: [beginMs] };
    nextAutosaveSlice();  // begin copied the cubes: that was this frame's share
  }
  function nextAutosaveSlice() {
    if (document.hidden) setTimeout(autosaveSlice, 16); else requestAnimationFrame(autosaveSlice);
  }
  // One slice now, the next at the next frame (or soon, in a hidden tab), until the file is whole.
  function autosaveSlice() {
    const job = autosaveJob;
    if (!job || stoppedReason || !store) {
      autosaveJob = null;
      if (store) store.postMessage({ op: 'discard' });
      return;
    }
    const t0 = performance.now();
    let done;
    try { done = Module._bl_autosave_step(AUTOSAVE_SLICE_MS, AUTOSAVE_SLICE_BYTES) === 1; } catch (e) { autosaveJob = null; return; }
    const ptr = Module._bl_autosave_data(), size = Module._bl_autosave_size();
    // This slice's piece of the file, copied into a buffer that the worker hands back once it has
    // taken the bytes: no fresh memory per slice (allocations here cost garbage collections).
    let piece = freeBuffers.pop();
    if (!piece || piece.byteLength < size) piece = new ArrayBuffer(Math.max(size, AUTOSAVE_SLICE_BYTES + 8192));
    new Uint8Array(piece, 0, size).set(Module.HEAPU8.subarray(ptr, ptr + size));
    store.postMessage({ op: 'piece', bytes: piece, size: size }, [piece]);
    if (done) store.postMessage({ op: 'commit', document: job.document || 'untitled', time: Date.now(), revision: job.revision });
    const ms = performance.now() - t0;
    job.steps += 1;
    job.totalMs += ms;
    job.bytes += size;
    job.longestMs = Math.max(job.longestMs, ms);
    job.slices.push(ms);
    if (!done) {
      nextAutosaveSlice();
      return;
    }
    autosaveJob = null;
    autosavedRevision = job.revision;
    api._metrics.autosave = { steps: job.steps, longestMs: job.longestMs, totalMs: job.totalMs, bytes: job.bytes,
      beginMs: job.beginMs, revision: job.revision, stored: false,
      medianMs: job.slices.sort(function (a, b) { return a - b; })[job.slices.length >> 1] };
  }
  function restoreAutosave() {
    return stored().then(function (saved) {
      if (!saved) return;
      const before = revision();
      api._deliverFile(new Uint8Array(saved.bytes), saved.document + '.brl', false);
      if (revision() === before) {  // it did not open: keep the start model, forget the record
        forgetStored();
        return;
      }
      savedRevision = before;  // restored work is still unsaved
      autosavedRevision = revision();
      const when = new Date(saved.time).toLocaleString();
      Module._bl_show_message && withString('Restored your unsaved work from ' + when + ' (Ctrl+Z goes back)',
        function (p) { Module._bl_show_message(p); });
      api._metrics.restoredAutosave = true;
    }).catch(function () {});
  }
  // The models of the start, in one order: the restored work, then a link's model, as a file
  // opened then would (Ctrl+Z goes back to what was there). embed.html's ?model= waits for this
  // too (api._startOpened), or a late restore would open over it.
  api._startOpened = ready.then(function () {
    openStore();
    return restoreAutosave().then(openStartLink).then(function () { setInterval(autosave, AUTOSAVE_MS); });
  }).catch(function () {});

  // ---- share links: a small model travels in the link itself, index.html#model=<its BRL file,
  // deflate-raw, base64url>&name=<name>, and opens with no server and no upload. A link is at
  // most MAX_LINK_CHARS long: browsers take far longer ones (Chromium about 2 MB), but mail and
  // chat apps cut or refuse long lines, and a cut link opens nothing. 32 KB hold about 8,000
  // cubes of one colour, 4 characters a cube (the spaceship's 188 cubes: a 1.1 KB link), but only
  // about 300 whose every face has a colour of its own.
  const MAX_LINK_CHARS = 32 * 1024;
  const MAX_LINK_MODEL_BYTES = 64 << 20;  // what a link may unpack to: a small link can unpack to gigabytes
  const kb = function (n) { return (n / 1024).toFixed(n < 10240 ? 1 : 0) + ' KB'; };
  function say(text) { if (isReady && !stoppedReason) api.showMessage(text); }

  function toBase64Url(bytes) {
    let binary = '';
    for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  }
  function fromBase64Url(text) {  // null when it is not base64url
    if (!/^[A-Za-z0-9_-]+={0,2}$/.test(text)) return null;
    let binary;
    try { binary = atob(text.replace(/-/g, '+').replace(/_/g, '/')); } catch (e) { return null; }
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }
  async function deflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new CompressionStream('deflate-raw'));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }
  // Rejects with a RangeError above `limit` bytes, with a TypeError when the data is not deflate.
  async function inflate(bytes, limit) {
    const reader = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw')).getReader();
    const pieces = [];
    let size = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      size += value.length;
      if (size > limit) {
        reader.cancel().catch(function () {});
        throw new RangeError('too big');
      }
      pieces.push(value);
    }
    const out = new Uint8Array(size);
    let at = 0;
    for (const p of pieces) { out.set(p, at); at += p.length; }
    return out;
  }

  // The page a link opens: this one, or for the embedded editor the full one beside it.
  function linkBase() {
    const u = new URL(location.href);
    u.hash = '';
    u.search = '';
    u.pathname = u.pathname.replace(/(^|\/)embed\.html$/, '$1index.html');
    return u.href;
  }
  // A document name that reads well in a link and as a file name, or '' (then none is sent).
  function linkName(name) {
    const n = String(name || '').replace(/\.brl$/i, '').replace(/[^A-Za-z0-9 ._-]+/g, '_').slice(0, 60).trim();
    return n === 'untitled' ? '' : n;
  }

  async function shareLink() {
    const nr = notReady();
    if (nr) return nr;
    if (typeof CompressionStream === 'undefined') return err('this browser cannot make links (it has no CompressionStream)');
    // The cubes themselves (type 1) whatever level is shown; in post-processing the mesh (type 2).
    const brl = api.export('brl', { subdiv: 0 });
    if (!(brl instanceof Uint8Array)) return brl;
    const name = linkName(api.state().document);
    const url = linkBase() + '#model=' + toBase64Url(await deflate(brl)) + (name ? '&name=' + encodeURIComponent(name) : '');
    if (url.length > MAX_LINK_CHARS) {
      return { ok: false, tooBig: true, size: url.length, limit: MAX_LINK_CHARS,
        error: 'the model is too big for a link (' + kb(url.length) + '; a link holds at most ' + kb(MAX_LINK_CHARS) + ')' };
    }
    return { ok: true, url: url, size: url.length };
  }

  async function copyLink() {
    const link = await shareLink();
    if (!link.ok) {
      say(link.tooBig ? 'This model is too big for a link: it needs ' + kb(link.size) + ', a link holds at most ' +
        kb(MAX_LINK_CHARS) + '. Save it as .brl (Ctrl+S) and send the file instead.' : 'Copy link: ' + link.error);
      return link;
    }
    try {
      if (!navigator.clipboard || !navigator.clipboard.writeText) throw new Error('this page has no clipboard (it needs https)');
      await navigator.clipboard.writeText(link.url);
    } catch (e) {
      const why = String((e && e.message) || e);
      showLinkToCopy(link.url);
      say('The browser did not let the page copy the link (' + why + '): it is shown above, to copy by hand.');
      return { ok: false, url: link.url, size: link.size, error: 'the clipboard was refused: ' + why };
    }
    say('Link copied (' + kb(link.size) + '): it opens this model in Bricklayer.');
    return link;
  }

  // When the clipboard is refused (a frame without clipboard-write, a plain http page): the
  // link in a field, selected, to copy by hand. It goes away with Close, Escape or a click in
  // the editor.
  function showLinkToCopy(url) {
    let box = document.getElementById('bl-link');
    if (!box) {
      box = document.createElement('div');
      box.id = 'bl-link';
      box.setAttribute('role', 'dialog');
      box.setAttribute('aria-label', 'Link to this model');
      const text = document.createElement('label');
      text.textContent = 'Copy this link (Ctrl+C): it opens this model in Bricklayer.';
      const field = document.createElement('input');
      field.readOnly = true;
      field.id = 'bl-link-url';
      text.htmlFor = field.id;
      const copy = document.createElement('button');
      copy.textContent = 'Copy';
      const close = document.createElement('button');
      close.textContent = 'Close';
      const hide = function () { box.hidden = true; };
      copy.addEventListener('click', function () {
        field.select();
        // A click of its own: the clipboard may say yes now; else the old way, on the selection.
        const done = navigator.clipboard && navigator.clipboard.writeText ? navigator.clipboard.writeText(field.value) : Promise.reject(new Error('no clipboard'));
        done.then(function () { hide(); say('Link copied.'); }, function () {
          if (document.execCommand && document.execCommand('copy')) { hide(); say('Link copied.'); }
          else say('The browser refused again: the link is selected, press Ctrl+C.');
        });
      });
      close.addEventListener('click', hide);
      box.addEventListener('keydown', function (e) { if (e.key === 'Escape') hide(); });
      if (Module.canvas) Module.canvas.addEventListener('pointerdown', hide);
      box.append(text, field, copy, close);
      document.body.appendChild(box);
    }
    const field = document.getElementById('bl-link-url');
    field.value = url;
    box.hidden = false;
    field.focus();
    field.select();
  }

  // The model of a link in the address (#model=...&name=...), or null.
  function linkInAddress() {
    const params = new URLSearchParams(location.hash.slice(1));
    return params.has('model') ? { data: params.get('model').trim(), name: linkName(params.get('name')) || 'shared' } : null;
  }
  // The link's file: {ok: true, bytes, name} or {ok: false, error} saying what is wrong with it.
  async function modelOfLink(link) {
    const bytes = fromBase64Url(link.data);
    if (!bytes) {
      return err("This link's model is damaged (it is not base64url text: it may have been cut short or changed when it was copied). Nothing was opened.");
    }
    if (typeof DecompressionStream === 'undefined') return err('This browser cannot open model links (it has no DecompressionStream).');
    let file;
    try {
      file = await inflate(bytes, MAX_LINK_MODEL_BYTES);
    } catch (e) {
      return err(e instanceof RangeError ? "This link's model unpacks to more than " + (MAX_LINK_MODEL_BYTES >> 20) + ' MB: it was not opened.'
        : "This link's model is damaged (its data does not unpack: it may have been cut short when it was copied). Nothing was opened.");
    }
    // A BRL file is text whose first word (after '#' comments) is 'type'; the reader checks the rest.
    const head = new TextDecoder('utf-8').decode(file.subarray(0, 4096)).replace(/#[^\n]*/g, '');
    if (!/^\s*type\s/.test(head)) return err('This link does not carry a Bricklayer model (its data is not a BRL file). Nothing was opened.');
    return { ok: true, bytes: file, name: link.name };
  }
  // Opens a link's model like a dropped file (the status bar, the camera, one undoable step).
  async function openLink(link) {
    const got = await (link.model || modelOfLink(link));
    if (!got.ok) {
      say(got.error);
      return got;
    }
    const before = revision();
    deliverFile(got.bytes, got.name + '.brl', false);
    if (revision() === before) return err('the link\'s model could not be opened: ' + api._status());  // the reader's message shows (red)
    const st = api.stats();
    say('Opened ' + got.name + ' from the link: ' + (st.cubes ? st.cubes + ' cubes' : st.faces + ' faces') + ' (Ctrl+Z goes back).');
    return { ok: true, name: got.name, cubes: st.cubes };
  }
  // The link is spent once opened (or found broken): a reload then restores the work as usual
  // instead of opening the link's model again.
  function forgetLinkInAddress() {
    try { history.replaceState(history.state, '', location.pathname + location.search); } catch (e) { /* a sandboxed frame */ }
  }
  // A link in the address at start: unpacked at once (it needs no wasm), opened once ready.
  const startLink = linkInAddress();
  if (startLink) startLink.model = modelOfLink(startLink);
  function openStartLink() {
    if (!startLink) return null;
    return openLink(startLink).then(forgetLinkInAddress, forgetLinkInAddress);
  }
  // A link pasted into the address bar of an open editor changes only the fragment.
  window.addEventListener('hashchange', function () {
    const link = linkInAddress();
    if (!link || !isReady || stoppedReason) return;
    openLink(link).then(forgetLinkInAddress, forgetLinkInAddress);
  });

  // ---- closing the page with unsaved changes asks first ----
  window.addEventListener('beforeunload', function (e) {
    if (!api.unsavedChanges()) return;
    e.preventDefault();
    e.returnValue = '';
  });

  // ---- drag and drop: a dropped file opens through the same path as a picked one ----
  function hasFiles(e) { return e.dataTransfer && Array.prototype.indexOf.call(e.dataTransfer.types || [], 'Files') >= 0; }
  window.addEventListener('dragover', function (e) {
    if (!hasFiles(e)) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
    document.body.classList.add('bl-dragging');
  });
  window.addEventListener('dragleave', function (e) {
    if (e.target === document.documentElement || e.target === Module.canvas || !e.relatedTarget) document.body.classList.remove('bl-dragging');
  });
  window.addEventListener('drop', function (e) {
    document.body.classList.remove('bl-dragging');
    if (!hasFiles(e)) return;
    e.preventDefault();
    const file = e.dataTransfer.files[0];
    if (!file) return;
    file.arrayBuffer().then(function (buf) { api._deliverUserFile(new Uint8Array(buf), file.name, 0); });
  });
})();
