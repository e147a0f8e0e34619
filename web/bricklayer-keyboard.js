// The on-screen keyboard for a finger. The editor draws its fields itself (ImGui on a canvas), and
// a canvas gives a phone or tablet no reason to show its keyboard. So a tap on a number or text
// field puts a real <input> over that field, focused within the tap (iOS shows the keyboard only
// then), and what is typed goes to the editor's field as it is typed. Enter, "Done", a tap
// elsewhere or leaving the field ends it and the keyboard closes; Escape restores the old value.
// The editor lists its fields with their kind and text in bricklayer._widgetRects().
(function () {
  'use strict';
  var canvas = document.getElementById('canvas');
  if (!canvas) return;
  var TAP_SLOP = 12;  // px: a finger that moved further dragged, it did not tap

  var box = document.createElement('div');
  box.id = 'bl-field';
  box.className = 'bl-field';
  box.hidden = true;
  var input = document.createElement('input');
  input.id = 'bl-field-input';
  input.type = 'text';
  input.autocomplete = 'off';
  input.spellcheck = false;
  input.setAttribute('autocorrect', 'off');
  input.setAttribute('autocapitalize', 'off');
  input.setAttribute('enterkeyhint', 'done');
  // Numeric keypads have no minus sign on every phone: signed fields get a sign key.
  var sign = document.createElement('button');
  sign.type = 'button';
  sign.className = 'bl-field-sign';
  sign.textContent = '\u00b1';
  sign.title = 'Change the sign';
  box.appendChild(input);
  box.appendChild(sign);
  document.body.appendChild(box);

  var editing = null;  // {id, kind, before}
  var start = null;    // where the one finger of a possible tap came down

  // end: 0 still typing, 1 the field was left (a tap elsewhere, Escape), 2 Enter / "Done" (which
  // also acts, as Enter in the editor's own field: the Export dialog's name exports; leaving
  // the field never does).
  var TYPING = 0, LEFT = 1, ENTER = 2;
  function call(id, text, end) {
    var api = window.bricklayer;
    if (api && api._fieldEdit) api._fieldEdit(id, text, end);
  }

  // The field the editor says a tap there reaches: a field under an open menu, list or dialog
  // is not reached (the tap is the menu's).
  function fieldAt(x, y) {
    var api = window.bricklayer;
    if (!api || !api._fieldAt) return null;
    var r = api._fieldAt(x, y);
    return r && r.field ? r : null;
  }

  function open(r) {
    editing = { id: r.id, kind: r.field, before: r.value };
    input.value = r.value;
    // 'numeric' keypads (counts), 'decimal' (signed numbers, with the sign key), or letters.
    input.inputMode = r.field === 'text' ? 'text' : r.field === 'float' ? 'decimal' : 'numeric';
    sign.hidden = !(r.field === 'int' || r.field === 'float');
    // The box covers the editor's field and nothing beside it (a tap on the next field must
    // reach that field): the sign key goes over the field's own steppers or label where it
    // has them, else inside the field, beside the text.
    var canvasBox = canvas.getBoundingClientRect();
    var own = r.w - r.fieldW;  // the widget's steppers and label, after its text part
    var signW = sign.hidden ? 0 : own >= 36 ? Math.min(44, own) : Math.min(44, Math.round(r.fieldW * 0.4));
    sign.style.flexBasis = signW + 'px';
    box.style.left = (canvasBox.left + r.x) + 'px';
    box.style.top = (canvasBox.top + r.y) + 'px';
    box.style.width = (r.fieldW + (own >= 36 ? signW : 0)) + 'px';
    box.style.height = r.h + 'px';
    box.hidden = false;
    input.focus();
    input.select();
    call(editing.id, input.value, TYPING);  // the editor's own editing of the field gives way
  }

  function close(keep, end) {
    if (!editing) return;
    var e = editing;
    editing = null;
    call(e.id, keep ? input.value : e.before, end || LEFT);
    box.hidden = true;
    input.blur();
  }

  canvas.addEventListener('touchstart', function (ev) {
    if (editing) close(true);  // a tap elsewhere ends the typing
    var t = ev.touches;
    start = t.length === 1 ? { x: t[0].clientX, y: t[0].clientY } : null;
  }, { capture: true, passive: true });
  canvas.addEventListener('touchmove', function (ev) {
    var t = ev.touches[0];
    if (start && t && Math.hypot(t.clientX - start.x, t.clientY - start.y) > TAP_SLOP) start = null;
  }, { capture: true, passive: true });
  canvas.addEventListener('touchend', function (ev) {
    if (!start || ev.touches.length) return;
    var t = ev.changedTouches[0];
    var canvasBox = canvas.getBoundingClientRect();
    var r = fieldAt(t.clientX - canvasBox.left, t.clientY - canvasBox.top);
    start = null;
    if (r) open(r);
  }, { capture: true, passive: true });

  input.addEventListener('input', function () {
    if (editing) call(editing.id, input.value, TYPING);
  });
  // The keys are the field's: the editor's keyboard shortcuts (SDL listens on the window) must not
  // see them, nor stop the browser from typing them.
  ['keydown', 'keyup', 'keypress'].forEach(function (type) {
    input.addEventListener(type, function (ev) {
      ev.stopPropagation();
      if (type !== 'keydown') return;
      if (ev.key === 'Enter') { ev.preventDefault(); close(true, ENTER); }
      else if (ev.key === 'Escape') { ev.preventDefault(); close(false, LEFT); }
    });
  });
  input.addEventListener('blur', function () { close(true, LEFT); });
  // The sign key acts on its press and keeps the focus (and the keyboard) on the field.
  function toggleSign(ev) {
    ev.preventDefault();
    var v = input.value.trim();
    input.value = v.charAt(0) === '-' ? v.slice(1) : '-' + v;
    if (editing) call(editing.id, input.value, TYPING);
  }
  sign.addEventListener('touchstart', toggleSign, { passive: false });
  sign.addEventListener('mousedown', toggleSign);
})();
