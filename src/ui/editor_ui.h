// The editor's window (thesis 4.4, Figures 4.18-4.20): menu bar, the AddCube / SelectMode /
// Move toolbars, the main 3D view, the next-cube preview, the Face form / Colour /
// Post-processing tabs and the status bar. Every edit it makes is a command run on the
// Session's editor. This header is free of ImGui; only the .cpp files include it.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "render/gizmo.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#include "render/view.h"
#include "session/session.h"
#include "ui/shortcuts.h"
#include "ui/widget_rects.h"

namespace bl::ui {

// Files as the platform offers them; the app fills this in (browser downloads / pickers on
// the web, the current directory and a path field natively).
struct PlatformFiles {
  // Hand a file to the user. Returns what the status bar says (e.g. the path written).
  std::function<std::string(const std::string& name, const std::vector<uint8_t>& bytes)> save;
  // Let the user choose a file (the browser's picker); null natively, where a path field is shown.
  std::function<void(const char* accept, std::function<void(std::string name, std::vector<uint8_t> bytes)>)> pick;
  // Read a file by path (the native path field); null on the web.
  std::function<bool(const std::string& path, std::vector<uint8_t>& bytes, std::string& error)> readPath;
  // Copy a link that carries the model (the page's bricklayer.copyLink(), which reports in the
  // status bar); null natively, where File has no Copy link.
  std::function<void()> copyLink;
  // A few short settings kept across visits (the export dialog's choices); "" when absent.
  // Null where nothing is kept.
  std::function<std::string(const std::string& key)> loadSetting;
  std::function<void(const std::string& key, const std::string& value)> storeSetting;
  // Writes a big export away from the editor (the browser's export worker) from the bytes of its
  // job (session/export_job.h); the platform then reports through
  // EditorUi::backgroundExportProgress and backgroundExportDone. cancelExport stops it (no report
  // follows). Null natively, where every export is written at once.
  std::function<void(const std::vector<uint8_t>& job)> startExport;
  std::function<void()> cancelExport;
};

// An export whose file holds at least this many faces is written in the background (where the
// platform can): at level 3 a shell of about 800 faces. Smaller ones are written at once.
inline constexpr size_t kBackgroundExportFaces = 50'000;

// A finger that stays this close (UI points) to where it came down taps or presses; further, it
// drags: up or down it scrolls a panel, sideways it drags the control under it.
inline constexpr float kTouchSlopPx = 12.0f;

// A touch point (SDL finger events), position in UI points.
struct Finger {
  int64_t id;
  float x, y;
};

// Menu items 44 px high for a finger while it lives (their height is the text plus the spacing).
class FingerSpacing {
 public:
  explicit FingerSpacing(bool on);
  ~FingerSpacing();
  FingerSpacing(const FingerSpacing&) = delete;
  FingerSpacing& operator=(const FingerSpacing&) = delete;

 private:
  bool on_;
};

class EditorUi {
 public:
  EditorUi(Session& session, PlatformFiles files);
  ~EditorUi();
  EditorUi(const EditorUi&) = delete;
  EditorUi& operator=(const EditorUi&) = delete;

  // After the GL context exists.
  bool initGraphics(std::string& error);
  // Applies the app's look to the ImGui style (after ImGui::CreateContext()).
  static void applyStyle(float uiScale);
  // Finger-sized controls: 16 px text in 44 px frames, wider spacing and scrollbars.
  static void applyFingerStyle();

  // One frame of widgets: between ImGui::NewFrame() and ImGui::Render().
  void build();
  // Draws the 3D views (main view into the window, preview into its texture) with GL:
  // after build(), before ImGui's draw data is rendered. fbWidth/fbHeight in pixels.
  void renderViews(int fbWidth, int fbHeight);

  // Input arrived this frame (the platform's events): the stepped work of a big model then
  // keeps to small shares of a frame for a while, so that the editor answers.
  void noteInput() { sinceInput_.lapMs(); }
  // A key that ImGui did not take for text input.
  void onKey(const KeyPress& press);
  // Touch: fingers down now (empty when all are up). One finger orbits, two pinch and pan.
  void onFingers(const std::vector<Finger>& fingers);
  // A touch screen: the toolbar then carries Undo and Redo (no keyboard for Ctrl+Z). Set by the
  // platform when the main pointer is coarse, and by the first finger.
  void setTouchScreen(bool on) { touchScreen_ = on; }
  bool touchScreen() const { return touchScreen_; }
  // The main pointer is a finger (the page's `pointer: coarse`): controls sized for it.
  void setCoarsePointer(bool on) { coarsePointer_ = on; touchScreen_ = touchScreen_ || on; }
  // One finger dragged over a panel scrolls it, as a touch screen's lists do.
  void scrollPanelByFinger(const Finger& now, const Finger& before);
  // Controls sized for a finger (at least 44 CSS px high): where the main pointer is coarse,
  // unless the View menu (or the JS API's setControlSize) says otherwise.
  enum class ControlSize { Auto, Mouse, Finger };
  void setControlSize(ControlSize c) { controlSize_ = c; }
  // Something placed by last frame's sizes moved this frame (a popup kept on the screen): the
  // loop draws another frame even when idle, so that it settles where it belongs.
  bool layoutSettling() const { return layoutSettling_; }
  bool fingerSized() const { return controlSize_ == ControlSize::Finger || (controlSize_ == ControlSize::Auto && coarsePointer_); }

  // The page's text field over a field (see widget_rects.h editFieldFromPage).
  void editField(const std::string& id, const std::string& text, FieldEnd end) { fieldEdits_[id] = {text, end}; }

  // Runs a command; a failure is shown (red) in the status bar. The result is returned.
  Json run(const Json& command);
  // Opens a file's bytes as the document (Open / Import / drop / JS API).
  Json openBytes(const std::string& name, std::vector<uint8_t> bytes);
  // Writes the document in a format through PlatformFiles::save ("brl", "obj", "stl", "glb", ...),
  // with the export dialog's last scale, unit, up axis and MTL choice (the whole model, as shown).
  Json exportAs(const std::string& format);
  // Writes what a request asks for through PlatformFiles::save (the dialog, the quick exports);
  // a big one through PlatformFiles::startExport, with a progress bar and Cancel in the view.
  Json exportRequest(const ExportRequest& request);
  // The background export's reports (from the platform): its stage and how far it is; its end
  // with what the status bar says.
  void backgroundExportProgress(const std::string& stage, double fraction);
  void backgroundExportDone(const std::string& message, bool isError);
  bool exportingInBackground() const { return backgroundExport_.active; }
  void cancelBackgroundExport();
  void frameModel();
  void frameSelection();  // the selection if there is one, else the model (key F)
  void setStatus(const std::string& text, bool isError = false);
  // After a frame that threw (out of memory): ImGui's frame is closed as it stands, the message
  // goes to the status bar.
  void recoverFromFailedFrame(const std::string& message);
  void followSessionReport();  // shows what the Session's last command or load did
  void toggleBuildMode();      // key B, the Build button and Edit > Build mode
  // The painting tools (issue 10): what a press in the view does while one is on. Each is a
  // toggle (its key, toolbar button and Edit menu item), and they and build mode exclude each other.
  enum class PaintTool { None, Brush, Fill, Eyedropper };
  void togglePaintTool(PaintTool tool);
  PaintTool paintTool() const { return paintTool_; }

  render::Camera& camera() { return camera_; }
  const render::Camera& camera() const { return camera_; }
  render::ViewSettings& viewSettings() { return settings_; }
  // The main view's rectangle in UI points (top-left origin) and the framebuffer scale.
  struct ViewRect {
    float x = 0, y = 0, w = 1, h = 1;
  };
  ViewRect viewRect() const { return viewRect_; }
  float pixelScale() const { return pixelScale_; }
  bool buildMode() const { return buildMode_; }
  const std::vector<WidgetRect>& widgetRects() const { return lastRects_; }
  // The same with each rectangle's window layer and popup flag (see WidgetRect).
  std::vector<WidgetRect> widgetRectsWithLayers() const;
  // The front window at a point (its id; 0 for none), and the text field a tap there reaches.
  unsigned windowAt(float x, float y) const;
  Json windowsJson() const;
  const WidgetRect* fieldAt(float x, float y) const;
  // Tests: the surface's build and its upload at most `ms` a frame (0: as in use).
  void setSurfaceBuildStepCap(double ms) { surfaceBuildStepCapMs_ = ms; }
  // A new surface still on its way to the screen: built over frames by the editor, then sent
  // to the GPU over frames by the main view (in post-processing: a new mesh's picking tree
  // still being built). The app keeps drawing; the view picks nothing.
  bool surfaceOnItsWay() const;
  // Milliseconds until the UI wants a frame though nothing happens (a tooltip coming up after its
  // delay), or -1: an idle app sleeps until then.
  double msUntilTimedFrame() const { return timedFrameMs_; }
  const std::string& statusText() const { return status_; }
  bool statusIsError() const { return statusError_; }
  // Camera, viewport and view state as JSON (for the tests' coordinate maths).
  Json debugState() const;
  // Tests: whether what the main view holds is what a whole upload would (post-processing's
  // local updates): {"corners", "wrong"} (read back from the GPU; slow).
  Json checkView() const;
  // The app's timing of the last frame drawn (ms): the whole frame, building the widgets, drawing.
  void setFrameTiming(double frameMs, double widgetsMs, double drawMs);

 private:
  struct PickTarget;
  enum class Drag { None, Pending, Orbit, Pan, Rect, PreviewOrbit, Paint, Gizmo };

  Editor& editor() { return session_.editor; }
  const Editor& editor() const { return session_.editor; }
  // textInset: how far the widget's label sits from each side (negative: the frame padding of
  // a button or tab); a list row's is half the item spacing.
  void record(const char* id, float textInset = -1.0f);
  // The same for a widget whose shown text ImGui does not report (a combo's choice, a line of
  // text): that text and the width it has.
  void recordText(const char* id, const char* text, float room);
  void noteShownText(size_t rectsBefore, const char* text, float room);  // on the rect just recorded, if any
  // A drop-down list (ImGui's combo) recorded with the choice it shows, and its rows: 44 px high
  // for a finger. beginList returns whether the list is open (then endList closes it).
  bool beginList(const char* label, const char* id, const char* shown, int comboFlags = 0);
  bool listRow(const char* label, bool selected, const char* id);
  void endList();
  // Fields that take typed text: drawn, recorded (with their kind and text) and given what the
  // page's own text field typed into them (a finger's on-screen keyboard).
  bool intField(const char* label, const char* id, int* value, bool count = false);
  bool floatField(const char* label, const char* id, float* value, float step, float stepFast, const char* format = "%.3f");
  bool textField(const char* label, const char* id, char* buffer, size_t size, bool enterReturns, int inputFlags = 0);
  // A colour picker that fits the screen (phone included): saturation/value square, hue and
  // alpha bars, a hex field (#RRGGBB or #RRGGBBAA, typed through the page's keyboard on a
  // touch screen). `color` changes while it is dragged; true on every change.
  bool colourPicker(const char* id, Rgba& color, float width);
  // A colour swatch (square, a button's height) with its label: a tap opens the picker and the
  // palette in a popup that fits the screen. onPick gets each colour chosen there.
  void colourSwatch(const char* label, const char* id, const Rgba& color, const char* tipLine,
                    const std::function<void(const Rgba&)>& onPick, bool withPalette);
  // A slider whose value is written beside its handle, never under it (ImGui centres it).
  bool valueSlider(const char* label, const char* id, int dataType, void* value, const void* min, const void* max,
                   const char* format);
  // A factor (0 to 1) as a number dragged sideways or typed: true once an edit is finished.
  bool factorField(const char* label, const char* id, float* value);
  void recordField(const char* id, const char* kind, std::string value, float fieldW = 0);
  bool takeFieldEdit(const char* id, std::string& text, FieldEnd& end);
  // The same for a number: true when the page typed into `id`; `typed` is its value if it is one.
  bool takeTypedFloat(const char* id, std::optional<float>& typed, FieldEnd& end);
  void tip(const char* commandName);
  void tipText(const char* text);
  void showDelayedTooltip();
  const char* shortcut(const char* commandName) const;

  // Panels (editor_ui.cpp, panels.cpp)
  void layout();
  void menuBar();
  void compactMenuBarItems();  // Undo, Redo and Panel at the end of a narrow screen's menu bar
  void toolbars();
  void addCubeControls(bool stacked);
  void selectModeButtons();
  void selectModeItems();      // the same as a list, for the narrow toolbar's Select menu
  void moveControls();
  void buildButtons();
  void undoRedoButtons();
  void paintToolButtons();     // Paint, Fill, Pick and the current colour (toolbar)
  void paintToolItems();       // the same as a list (the phone's Paint menu, the Edit menu)
  // The current colour (its picker: any colour), the model's colours and the recent ones.
  void paletteControls(bool inPopup);
  // The model's colours and the recent ones as swatches (a tap makes one the current colour),
  // in rows at most `width` wide (0: the room there is).
  void paletteSwatches(bool inPopup, float width = 0);
  void paintTab();
  void sidePanel();
  void previewPanel();
  void faceFormTab();
  void colourTab();
  void postProcessingTab();
  void statusBar();
  void dialogs();
  void viewWindow();
  void contextMenu();
  void mirrorMenu(const std::string& idPrefix);
  // Merge, Split and Scale of Cube (entity cubes), as menu items: the Edit menu, the context menu
  // and the toolbar's Entity list.
  void entityCubeItems(const std::string& idPrefix);
  void entityDropdown();
  void drawMirrorPreview();
  // Symmetry mode: the toolbar's list (and Edit > Symmetry), and the planes the view draws.
  void symmetryDropdown(bool compact);
  void symmetryControls(const std::string& idPrefix);
  std::vector<render::MirrorPlane> symmetryPlanes() const;
  bool selectedCellRange(int axis, int& lo, int& hi) const;

  // The main view's input and picking (view_input.cpp)
  void handleViewInput(bool hovered);
  PickTarget pick(glm::vec2 viewPixel);
  void clickSelect(const PickTarget& target, bool additive);
  void selectAt(glm::vec2 viewPixel, bool additive);  // a click's selection at that pixel
  void rectSelect(glm::vec2 a, glm::vec2 b, bool additive);
  void buildAt(glm::vec2 viewPixel);
  // Painting: a click or tap with the tool on, and a stroke's path (view pixels). A stroke sends
  // one paint command per frame for the faces it newly passed over, each adding to the stroke's
  // undo step, so the view shows the colours while the drag goes on.
  void paintToolAt(glm::vec2 viewPixel);
  void strokeTo(glm::vec2 viewPixel);
  void endStroke();
  void updateHover(glm::vec2 viewPixel, bool inside);
  std::string describe(const PickTarget& target) const;  // "Cube (1, 0, 2), top face"...
  std::vector<uint32_t> displayFacesOfCell(const glm::ivec3& cell) const;
  glm::vec2 toViewPixel(float x, float y) const;

  // The transform gizmo on the selection (gizmo_input.cpp; its maths in render/gizmo.h): axis
  // handles that move (and in post-processing scale) the selection by dragging, one command
  // when let go.
  struct GizmoTarget {
    bool any = false;
    glm::vec3 centre{0.0f}, lo{0.0f}, hi{0.0f};  // where the handles stand; the selection's box
  };
  const GizmoTarget& gizmoTarget();
  render::GizmoLayout gizmoLayout();  // not visible when there is nothing to move
  float gizmoLengthPx() const;        // view pixels
  float gizmoGrabPx(bool finger) const;
  bool startGizmoDrag(glm::vec2 viewPixel, bool byTouch, int64_t finger);
  void updateGizmoDrag(glm::vec2 viewPixel);
  void finishGizmoDrag(bool commit);
  void drawGizmo();
  std::string gizmoTip(const render::GizmoPick& handle) const;
  std::string gizmoDragLabel() const;  // "+3 x", "x 1.50"
  Json gizmoDebug() const;

  void syncPreview();
  void exportDialog();  // File > Export... (export_dialog.cpp)
  ExportRequest requestWithChoices(const std::string& format) const;
  void saveDocument();
  void openDialog(const char* accept);
  void newDocument();

  Session& session_;
  PlatformFiles files_;

  render::Renderer renderer_;
  render::SceneView mainView_, previewView_;
  render::RenderTarget previewTarget_;
  render::Camera camera_, previewCamera_;
  render::ViewSettings settings_, previewSettings_;
  std::unique_ptr<Editor> previewEditor_;  // one cube with the next cube's attributes
  FaceAttr previewAttr_;
  int previewLevel_ = -1;
  bool graphicsReady_ = false;
  bool swapped_ = false;  // main view shows the next cube, the small window the model
  bool framedOnce_ = false;
  bool rectThrough_ = false;  // a rectangle selects hidden elements too (Select > Through)
  // frameIfOutgrown(): the model's size (bounding-box diagonal) at the last revision seen.
  void frameIfOutgrown();
  uint64_t outgrowRevision_ = 0;
  float outgrowSize_ = 0.0f;
  bool frameWhenBuilt_ = false;  // frame the model once its surface is whole
  // A frame's share of a big model's stepped work: its shell and surface (Editor::stepSurface),
  // then their upload and picking tree (the main view's syncs); see stepBudgetMs().
  static constexpr double kSurfaceBuildBudgetMs = 25.0;
  double surfaceBuildBudgetMs_ = kSurfaceBuildBudgetMs;
  double stepWorkMs_ = 0;  // spent on it since this frame began (until then: in the last one)
  Stopwatch sinceInput_;
  double stepBudgetMs(double sinceLastFrame) const;
  // Which work is stepped (the model's revision and level): a new one starts small again.
  uint64_t stepWorkNow() const;
  uint64_t stepWork_ = 0;
  // The main view's sync, its upload step taking what is left of this frame's share.
  void syncMainView();
  double surfaceBuildStepCapMs_ = 0;  // tests: at most this per frame (0: no cap)
  double surfaceBuildMs_ = 0;  // building the surface since the last timed mesh (all its frames)
  Stopwatch betweenFrames_;
  Phase shownPhase_ = Phase::Modelling;  // the phase the tabs were last drawn for

  ViewRect viewRect_, previewRect_, panelRect_;
  // A narrow or low screen (a phone): one toolbar row whose groups open as lists, and the side
  // panel folded away; Panel (menu bar) shows it as a bottom sheet (portrait) or a drawer.
  bool compact_ = false;
  bool rowOfLists_ = false;  // the toolbar as one row of lists (a phone; any finger-sized layout)
  bool layoutSettling_ = false;
  bool panelOpen_ = false;
  bool undoInToolbar_ = false;  // the menu bar has no room for Undo and Redo
  float pixelScale_ = 1.0f;
  float toolbarBottom_ = 60.0f, statusHeight_ = 26.0f;
  float toolbarGroupWidth_[12] = {};

  // Mirror: the plane under the pointer in a Mirror menu (this frame, and shown from last frame)
  struct MirrorPreview {
    int axis = -1, plane = 0;
  };
  MirrorPreview mirrorPreview_, mirrorPreviewShown_;
  int mirrorAt_ = 0;
  // The Symmetry list's plane fields, kept while their axis is off (the planes in use win).
  float symmetryPlane_[3] = {0, 0, 0};

  // Toolbar fields
  int addPos_[3] = {0, 0, 0}, batchCount_[3] = {2, 2, 2};
  bool batch_ = false;
  int moveDistance_ = 1;
  bool buildMode_ = false;
  PaintTool paintTool_ = PaintTool::None;
  bool openPaintList_ = false;  // a portrait phone's Select list asked for the Paint list
  struct Stroke {
    bool active = false;
    bool sent = false;          // a paint command went out: the next ones continue the stroke
    bool byTouch = false;
    glm::vec2 last{0.0f};       // view pixel reached
    std::set<uint64_t> faces;   // passed over (faceSelKey), each sent once
  } stroke_;
  // The palette's model colours, computed again when the model changed (not during a stroke).
  std::vector<Rgba> modelColors_;
  uint64_t modelColorsRevision_ = 0;
  bool multiSelect_ = false;  // a tap adds to (or takes from) the selection: Ctrl for a finger
  // Post-processing fields
  float ppPos_[3] = {0, 0, 0};
  bool ppRelative_[3] = {true, true, true};
  double ppCentre_[3] = {0, 0, 0};  // the selection's centre, shown in the absolute fields
  uint64_t ppFieldsRevision_ = 0, ppFieldsSelection_ = 0;  // what the centre was computed for
  void refreshPostFields();
  float ppScale_[3] = {1, 1, 1};

  // Face form and Colour tabs: edited copies of the first selected element's attributes,
  // refreshed from the model while no widget is being dragged.
  FaceFactors formFactors_[kDirCount];
  Rgba formColor_;
  bool formSmooth_ = true;
  bool colourPending_ = false;  // the picker changed the colour; sent when it is let go
  float swatchPopupW_ = 0, swatchPopupH_ = 0;  // the colour popup's size last frame (to keep it on screen)
  float swatchPopupX_ = 0, swatchPopupY_ = 0;  // and where it was put
  std::map<std::string, std::array<char, 16>> hexFields_;  // each picker's hex field
  uint64_t formRevision_ = 0, formSelectionRevision_ = 0;
  void refreshForm();

  // Frame-time overlay (View > Frame times): the last frame and the last edit, by stage (ms).
  bool showFrameTimes_ = false;
  double frameMs_ = 0, widgetsMs_ = 0, drawMs_ = 0, frameMsAverage_ = 0;
  struct EditTimes {
    double command = 0, mesh = 0, buffers = 0, picking = 0, selection = 0;
    size_t faces = 0;
    size_t slots = 0, slotsTotal = 0, bytes = 0;  // shell slots redone of all, bytes sent to the GPU
  } lastEdit_;
  uint64_t timedGeneration_ = 0;
  void noteEditTimes();
  void frameTimesOverlay();
  void surfaceBuildOverlay();  // progress of a surface built over several frames, with Cancel
  void backgroundExportOverlay();  // progress of an export in the background, with Cancel
  struct BackgroundExport {
    bool active = false;
    std::string format;       // "GLB"
    std::string stage = "Starting";
    double fraction = 0.0;
  } backgroundExport_;

  // Status bar
  std::string status_, hoverTip_;
  // A tooltip shows after the pointer rests this long on an item (its tip is in the status bar at once).
  static constexpr double kTooltipDelayMs = 700;
  size_t tooltipItem_ = 0;  // what has been hovered since tooltipHover_ began
  bool tooltipAsked_ = false;  // a hovered item had a tip in the frame built last
  Stopwatch tooltipHover_;
  double timedFrameMs_ = -1;  // see msUntilTimedFrame()
  std::string tooltipShown_;  // in the frame built last
  bool statusError_ = false;
  bool statusClipped_ = false;  // the message or tip did not fit beside the counters
  uint64_t shownReport_ = 0;
  const std::string& shownStatus() const;  // what the status bar's left side says
  bool dialogOpen() const;                 // a menu, popup, dialog or help window is open

  // Dialogs
  bool closeDialogs_ = false;  // Escape: close every popup, dialog and help window
  bool showShortcuts_ = false, showAbout_ = false, wantOpenPath_ = false, wantSaveAs_ = false,
       wantConfirmPost_ = false;
  std::string openAccept_;
  // File > Export...: the last choices (the quick exports use them too), kept across visits
  // through PlatformFiles' settings: restored when the UI starts, stored by each export.
  struct ExportChoices {
    std::string format = "obj";
    int level = -1;       // -1: the level shown
    float scale = 1.0f;   // one cube = scale x unit
    int unit = -1;        // an io::LengthUnit, or -1: the file's own (mm for STL, m for glTF)
    int up = -1;          // an io::UpAxis, or -1: the format's default
    bool linearColours = false;
    bool selectionOnly = false;
  } exportChoices_;
  void restoreExportChoices();
  void storeExportChoices() const;
  bool wantExport_ = false;
  std::string exportError_;  // the last failed export, shown in the dialog
  char exportName_[128] = "";
  char pathField_[512] = "";
  char nameField_[128] = "";

  // View interaction
  Drag drag_ = Drag::None;
  glm::vec2 dragStart_{0.0f}, dragNow_{0.0f};
  int dragButton_ = -1;
  bool wantContextMenu_ = false;
  std::vector<Finger> fingers_;
  // One touch gesture, from the first finger down to the last finger up: a tap of two fingers
  // undoes, of three redoes; one finger held still opens the context menu (a long press).
  struct TouchGesture {
    double start = 0;           // ImGui time when the first finger came down
    int maxFingers = 0;         // most fingers down at once
    bool moved = false;         // a finger went further than a tap allows from where it came down
    bool vertical = false;      // and first went more up or down than sideways (a scroll)
    bool startedInView = false;
    bool longPressed = false;   // the menu opened: the release is no click
    bool rectangle = false;     // the held finger dragged on: it selects a rectangle
    bool painted = false;       // a finger's paint stroke ran: the release is no tap
    bool onGizmo = false;       // the first finger came down on a gizmo handle: it drags that
    unsigned scrollWindow = 0;  // the panel a one-finger drag scrolls (ImGui 1.86 scrolls by wheel only)
    std::vector<Finger> down;   // where each finger came down
  } gesture_;
  bool dragByTouch_ = false;    // the view's press came from a finger
  bool contextAtFinger_ = false;  // the context menu opens beside the finger, not under it
  glm::vec2 contextFinger_{0.0f};
  bool touchScreen_ = false;
  bool coarsePointer_ = false;
  ControlSize controlSize_ = ControlSize::Auto;
  int appliedFingerSized_ = -1;  // the style in use: 0 mouse, 1 finger
  float mouseFontScale_ = 0;     // ImGui's font scale for the mouse style (set by ImGuiHost)
  void applyControlSize();
  // The gizmo: as laid out this frame, under the mouse, dragged.
  float ppDragSnap_ = 0.1f;  // post-processing: a handle moves by multiples of this (0: freely)
  render::GizmoLayout gizmoShown_;
  render::GizmoPick gizmoHover_;
  struct GizmoDrag {
    bool active = false, byTouch = false;
    int64_t finger = 0;
    render::GizmoPick handle;
    GizmoTarget target;  // at the press
    float worldLength = 0;
    float startParam = 0;
    float amount = 0;    // the snapped distance (move) or factor (scale) it would commit now
    glm::vec2 startPixel{0.0f};  // where it was grabbed (view pixels) and how far it went since:
    float furthestPx = 0;        // one that never went further than a tap's slop is a tap
  } gizmoDrag_;
  // A finger that grabbed a handle also sends an emulated mouse press (maybe a frame late):
  // it is no click.
  bool swallowTouchPress_ = false;
  GizmoTarget gizmoTarget_;
  uint64_t gizmoTargetRevision_ = ~uint64_t(0), gizmoTargetSelection_ = ~uint64_t(0);
  Phase gizmoTargetPhase_ = Phase::Modelling;
  glm::vec2 lastHoverPixel_{-1.0f};
  uint64_t hoverGeneration_ = ~uint64_t(0);
  SelectMode hoverMode_ = SelectMode::None;
  bool hoverBuild_ = false;
  PaintTool hoverTool_ = PaintTool::None;
  std::string hoverWhat_;  // what is under the pointer, for the status bar

  std::vector<WidgetRect> rects_, lastRects_;
  struct FieldEdit {
    std::string text;
    FieldEnd end = FieldEnd::Typing;
  };
  std::map<std::string, FieldEdit> fieldEdits_;  // by widget id, until the field is drawn
};

}  // namespace bl::ui
