// The control walk (controls-walk.mjs) in state 1, "modelling, None mode, nothing selected";
// the other state of its phase presses each control with the other input (mouse / finger).
import { test } from 'node:test';
import { walkControls, states } from './controls-walk.mjs';

test(`every control, pressed by mouse or by finger: ${states[1].name}`, async () => {
  // The controls that once crashed, and the ones behind menus and dialogs, that this state shows.
  await walkControls(1, ['addcube.batch', 'build.toggle', 'file.export_glb', 'context.extrude', 'saveas.ok',
    'mode.edge', 'colour.picker']);
});
