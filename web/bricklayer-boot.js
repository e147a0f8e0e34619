// Starts the editor on its page (index.html, embed.html): the loading overlay, a plain message when
// the browser has no WebGL2, then bricklayer.js. Load it after web/bricklayer-api.js.
(function () {
  // The site's root, where sw.js lives, is this script's folder's parent (web/..).
  var siteRoot = new URL('..', (document.currentScript && document.currentScript.src) || location.href);
  var overlay = document.getElementById('overlay');
  var statusEl = document.getElementById('status');
  function fail(text) {
    overlay.classList.add('failed');
    overlay.classList.remove('hidden');
    statusEl.textContent = text;
    if (/^Bricklayer stopped/.test(text) && !document.getElementById('bl-reload')) {
      var button = document.createElement('button');
      button.id = 'bl-reload';
      button.textContent = 'Reload';
      button.onclick = function () { location.reload(); };
      overlay.appendChild(button);
    }
  }
  window.bricklayer.on('status', function (t) { if (t) statusEl.textContent = t; });
  window.bricklayer.on('error', fail);
  window.bricklayerReady.then(function () {
    overlay.classList.add('hidden');
    registerServiceWorker();
  }, function (e) { fail(String(e.message || e)); });

  // Offline use (sw.js): registered once the editor runs, so that its downloads do not slow the
  // start. Only by a page of its own (a page that frames the editor did not ask for a copy of
  // the site), and only where service workers exist (https or localhost).
  function registerServiceWorker() {
    if (!('serviceWorker' in navigator) || !window.isSecureContext || window.top !== window) return;
    navigator.serviceWorker.register(new URL('sw.js', siteRoot), { updateViaCache: 'none' }).catch(function (e) {
      console.warn('Bricklayer: no offline use (' + (e.message || e) + ')');
    });
  }
  var probe = document.createElement('canvas').getContext('webgl2');
  if (!probe) {
    window.bricklayer._fail('Bricklayer needs WebGL 2, which this browser does not provide (or it is switched off). ' +
         'Try a current Chrome, Firefox, Edge or Safari, and check that hardware acceleration is enabled.');
    return;
  }
  var lose = probe.getExtension('WEBGL_lose_context');
  if (lose) lose.loseContext();
  var app = document.createElement('script');
  app.src = 'bricklayer.js';
  app.async = true;
  app.onerror = function () { fail('Could not load bricklayer.js'); };
  document.body.appendChild(app);
  var canvas = document.getElementById('canvas');
  canvas.addEventListener('mousedown', function () { this.focus(); });
  canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });  // the editor's own menu
})();
