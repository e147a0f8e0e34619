// The control walk (controls-walk.mjs) in state 2, "post-processing, Face mode, faces selected";
// the other state of its phase presses each control with the other input (mouse / finger).
import { test } from 'node:test';
import { walkControls, states } from './controls-walk.mjs';

test(`every control, pressed by mouse or by finger: ${states[2].name}`, async () => {
  // The controls that once crashed, and the ones behind menus and dialogs, that this state shows.
  await walkControls(2, ['post.scale', 'post.move', 'mode.edge', 'file.export_glb', 'saveas.ok']);
});
