// The command registry (after Goxel's action registry): every command's name, label, help
// text, default shortcut and undo behaviour. Menus, toolbars, shortcuts, the JS API and the
// tests all read it; Editor::run dispatches through it.
//
// Commands (arguments in JSON; a missing optional argument takes the default shown):
//  modelling phase
//   addCube        x, y, z, nx=1, ny=1, nz=1   add one cube, or a batch nx*ny*nz from (x,y,z)
//   extrude        faces=selection             one new cube against each selected face
//   delete         cubes=selection             delete the selected cubes (or the cubes of selected faces)
//   move           direction "+x".."-z", distance=1   move the selected cubes
//   mirror         axis "x"|"y"|"z", side "+"|"-" or plane N
//                  copy the selected cubes mirrored about a lattice plane: by default (side "+")
//                  the far face of their bounding box on that axis, so the copy attaches;
//                  side "-" the near face; plane N the plane axis = N (0: the world plane)
//  Every successful command's result carries "message": what it did, for the status bar
//  ("Extruded 2 faces: 2 cubes added", "Deleted 3 cubes", "Undo: Move").
//   setFaces       color [r,g,b,a], preset, factors {face,edge,vertex}, smooth, dir (one face of each cube)
//                  set attributes of the selected faces, or of all faces of the selected cubes
//   setNewCube     color, preset, factors, smooth    attributes of the next cube (preview window);
//                  its colour is also the current paint colour
//   paint          faces [[x,y,z,"top"],..], color=current, continue=false
//                  colour those faces; continue: add them to the stroke the last paint began
//                  (one undo step "Paint N faces"), if nothing else changed the model since
//   fill           face [x,y,z,"top"], color=current   colour the face and every face reached
//                  from it across shell edges through faces of its colour (one undo step)
//   pickColor      face [x,y,z,"top"]          eyedropper: the face's colour becomes the current one
//   setSubdivLevel level 0..4                  the live subdivision shown (view setting)
//   enterPostProcessing level=current          turn the model into a free mesh (undoable)
//  post-processing phase
//   ppMove         mode "relative"|"absolute"|"centre", x, y, z (only the axes given)
//   ppScale        x=1, y=1, z=1               scale the selected vertices about their centre
//   ppColor        color                       colour of the selected faces
//   ppSmooth       smooth                      smooth flag of the selected faces
//   ppSubdivide    level=1                     subdivide the whole mesh and apply
//   ppSubdivideSelected                        subdivide only the selected faces, keeping the mesh closed
//  both phases
//   setSelectMode  mode "none"|"vertex"|"edge"|"face"|"body"|"all"
//   select         faces, cubes, vertices, edges (lists), add=false, toggle=false
//                  modelling: faces [[x,y,z,"top"],..], cubes [[x,y,z],..], vertices [[x,y,z],..]
//                  post-processing: faces [i,..], vertices [i,..], edges [[a,b],..]
//   selectAll, selectNone
//   new            start an empty model (undoable)
//   undo, redo
#pragma once
#include <string>
#include <vector>

#include "core/edit/editor.h"

namespace bl {

struct CommandInfo {
  const char* name;
  const char* label;     // for menus and buttons
  const char* help;      // status-bar tip
  const char* shortcut;  // e.g. "Ctrl+Z", "" for none
  bool undoable;
};

const std::vector<CommandInfo>& commands();
const CommandInfo* findCommand(const std::string& name);

}  // namespace bl
