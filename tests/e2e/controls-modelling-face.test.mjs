// The control walk (controls-walk.mjs) in state 0, "modelling, Face mode, a face selected";
// the other state of its phase presses each control with the other input (mouse / finger).
import { test } from 'node:test';
import { walkControls, states } from './controls-walk.mjs';

test(`every control, pressed by mouse or by finger: ${states[0].name}`, async () => {
  // The controls that once crashed, and the ones behind menus and dialogs, that this state shows.
  await walkControls(0, ['addcube.batch', 'addcube.nx', 'build.toggle', 'file.export_glb', 'edit.mirror_plus_x',
    'context.extrude', 'post.confirm', 'saveas.ok', 'mode.edge', 'colour.picker']);
});
