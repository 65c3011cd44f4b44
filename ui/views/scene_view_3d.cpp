#include "ui/views/scene_view_3d.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkPointData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkLookupTable.h>
#include <vtkProperty.h>
#include <vtkScalarBarActor.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "ui/views/colormap.h"

namespace fslab::ui {
namespace {

using Vec3 = Eigen::Vector3d;

// Sizes in metres, chosen for rigs a metre or two above the floor.
constexpr double kCameraGlyph = 0.18;
constexpr double kAxisLength = 0.15;
constexpr double kLandmarkRadius = 0.035;
constexpr double kGridStep = 0.25;

// Line geometry with one colour per line.
class LineBuilder {
 public:
  void add(const Vec3& a, const Vec3& b, const unsigned char rgb[3]) {
    const vtkIdType ia = points_->InsertNextPoint(a.data());
    const vtkIdType ib = points_->InsertNextPoint(b.data());
    const vtkIdType ids[2] = {ia, ib};
    lines_->InsertNextCell(2, ids);
    colors_->InsertNextTypedTuple(rgb);
  }
  vtkSmartPointer<vtkActor> actor(double line_width) {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points_);
    poly->SetLines(lines_);
    poly->GetCellData()->SetScalars(colors_);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLineWidth(float(line_width));
    actor->GetProperty()->LightingOff();
    return actor;
  }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> lines_;
  vtkSmartPointer<vtkUnsignedCharArray> colors_ = [] {
    auto c = vtkSmartPointer<vtkUnsignedCharArray>::New();
    c->SetNumberOfComponents(3);
    return c;
  }();
};

// An actor drawing `poly` (its scalars, if any, give the colours).
vtkSmartPointer<vtkActor> actorOf(vtkPolyData* poly) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

// A sphere of `radius` m at `centre`, in one colour.
vtkSmartPointer<vtkActor> sphereActor(const Vec3& centre, double radius, double r, double g, double b) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre.x(), centre.y(), centre.z());
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(14);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  return actor;
}

vtkSmartPointer<vtkActor> filledQuad(const Vec3 corners[4], double r, double g, double b,
                                     double opacity) {
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 4; ++i) points->InsertNextPoint(corners[i].data());
  vtkNew<vtkCellArray> polys;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  polys->InsertNextCell(4, ids);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(polys);
  auto actor = actorOf(poly);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetOpacity(opacity);
  actor->GetProperty()->LightingOff();
  return actor;
}

vtkSmartPointer<vtkBillboardTextActor3D> label(const std::string& text, const Vec3& at,
                                               double r, double g, double b) {
  auto actor = vtkSmartPointer<vtkBillboardTextActor3D>::New();
  actor->SetInput(text.c_str());
  actor->SetPosition(at.x(), at.y(), at.z());
  actor->GetTextProperty()->SetFontSize(14);
  actor->GetTextProperty()->SetColor(r, g, b);
  actor->GetTextProperty()->SetJustificationToCentered();
  actor->GetTextProperty()->BoldOn();
  return actor;
}

// The rectangle's corners, counter-clockwise seen from above.
std::vector<Vec3> areaCorners(const TargetArea& a, double y) {
  const double d = a.direction_deg * std::numbers::pi / 180.0;
  const Vec3 along(std::sin(d), 0, std::cos(d));
  const Vec3 across(std::cos(d), 0, -std::sin(d));
  const Vec3 c(a.center.x(), y, a.center.z());
  const double hl = a.length / 2, hw = a.width / 2;
  return {c - hl * along - hw * across, c - hl * along + hw * across,
          c + hl * along + hw * across, c + hl * along - hw * across};
}

}  // namespace

struct SceneView3D::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  std::vector<vtkSmartPointer<vtkProp>> props;

  Rig rig;
  Landmarks landmarks;
  std::optional<TargetArea> area;
  HeightGrid grid;
  std::vector<FloorSample> samples;
  std::vector<ObjectModel> objects;
  int selected_object = 0;
  std::optional<std::pair<Vec3, Vec3>> ruler;
  vtkNew<vtkCellPicker> picker;
  vtkNew<vtkCallbackCommand> click;
  SceneView3D* owner = nullptr;
  void addRuler();
  double exaggeration = 1.0;
  int cameras_shown = 0;
  int cells_shown = 0, samples_shown = 0, objects_shown = 0;
  std::optional<ColorRange> range;

  void addHeights();
  void addObjects();
  void rebuild();
  void addProp(vtkSmartPointer<vtkProp> p) {
    renderer->AddViewProp(p);
    props.push_back(std::move(p));
  }
  // Bounds of everything on the plane (x, z) plus the highest point, for the grid and
  // the camera.
  void contentBounds(double* xmin, double* xmax, double* zmin, double* zmax, double* ymax) const;
  void render() {
    if (widget->isVisible()) window->Render();
    widget->update();
  }
};

void SceneView3D::Impl::contentBounds(double* xmin, double* xmax, double* zmin, double* zmax,
                                      double* ymax) const {
  std::vector<Vec3> pts;
  for (const RigCamera& cam : rig.cameras) {
    if (cam.pose) pts.push_back(cam.pose->position);
  }
  for (const Landmark& lm : landmarks.landmarks) pts.push_back(lm.position);
  if (area) {
    for (const Vec3& c : areaCorners(*area, 0)) pts.push_back(c);
  }
  for (const ObjectModel& o : objects) {
    const double r = 0.5 * o.major;
    pts.push_back(Vec3(o.x - r, o.height, o.z - r));
    pts.push_back(Vec3(o.x + r, 0, o.z + r));
  }
  if (pts.empty()) pts = {Vec3(-1, 0, -1), Vec3(1, 1, 1)};
  *xmin = *zmin = 1e300;
  *xmax = *zmax = *ymax = -1e300;
  for (const Vec3& p : pts) {
    *xmin = std::min(*xmin, p.x());
    *xmax = std::max(*xmax, p.x());
    *zmin = std::min(*zmin, p.z());
    *zmax = std::max(*zmax, p.z());
    *ymax = std::max(*ymax, p.y());
  }
}

void SceneView3D::Impl::rebuild() {
  for (auto& p : props) renderer->RemoveViewProp(p);
  props.clear();

  // Base plane: a dark quad a little below Y = 0 and a grid on it, padded around the
  // content and aligned to the grid step; the world X (red) and Z (blue) axes brighter.
  double xmin, xmax, zmin, zmax, ymax;
  contentBounds(&xmin, &xmax, &zmin, &zmax, &ymax);
  const double pad = 1.0;
  xmin = std::floor((xmin - pad) / kGridStep) * kGridStep;
  xmax = std::ceil((xmax + pad) / kGridStep) * kGridStep;
  zmin = std::floor((zmin - pad) / kGridStep) * kGridStep;
  zmax = std::ceil((zmax + pad) / kGridStep) * kGridStep;
  {
    const Vec3 quad[4] = {Vec3(xmin, -0.004, zmin), Vec3(xmax, -0.004, zmin),
                          Vec3(xmax, -0.004, zmax), Vec3(xmin, -0.004, zmax)};
    addProp(filledQuad(quad, 0.22, 0.23, 0.25, 1.0));
    LineBuilder grid;
    const unsigned char minor[3] = {95, 100, 108};
    const unsigned char x_axis[3] = {200, 70, 70};
    const unsigned char z_axis[3] = {70, 110, 220};
    for (double x = xmin; x <= xmax + 1e-9; x += kGridStep) {
      grid.add(Vec3(x, 0, zmin), Vec3(x, 0, zmax), std::abs(x) < 1e-9 ? z_axis : minor);
    }
    for (double z = zmin; z <= zmax + 1e-9; z += kGridStep) {
      grid.add(Vec3(xmin, 0, z), Vec3(xmax, 0, z), std::abs(z) < 1e-9 ? x_axis : minor);
    }
    addProp(grid.actor(1.0));
  }

  if (area) {
    const std::vector<Vec3> c = areaCorners(*area, 0.002);
    const Vec3 quad[4] = {c[0], c[1], c[2], c[3]};
    addProp(filledQuad(quad, 0.2, 0.85, 0.3, 0.3));
    LineBuilder outline;
    const unsigned char green[3] = {60, 230, 90};
    for (int i = 0; i < 4; ++i) outline.add(c[i], c[(i + 1) % 4], green);
    addProp(outline.actor(2.5));
  }

  // Cameras: a pyramid from the optical centre along +z (the image's outline at depth
  // kCameraGlyph, not its field of view, which a fisheye's > 180 degrees would make a
  // useless shape), a triangle on the image's top edge (-y), and the frame's axes.
  cameras_shown = 0;
  const unsigned char cam_colors[2][3] = {{255, 140, 60}, {90, 200, 255}};
  // Labels sit above each camera, pushed away from the rig's centre so that the names
  // of cameras a baseline apart do not overlap.
  Vec3 rig_centre = Vec3::Zero();
  int posed = 0;
  for (const RigCamera& cam : rig.cameras) {
    if (cam.pose) {
      rig_centre += cam.pose->position;
      ++posed;
    }
  }
  if (posed > 0) rig_centre /= posed;
  for (const RigCamera& cam : rig.cameras) {
    if (!cam.pose) continue;
    const unsigned char* col = cam_colors[cameras_shown % 2];
    const Pose& pose = *cam.pose;
    const double s = kCameraGlyph, a = 0.5 * kCameraGlyph;
    const Vec3 o = pose.position;
    const Vec3 corner[4] = {pose.worldFromCam(Vec3(-a, -a, s)), pose.worldFromCam(Vec3(a, -a, s)),
                            pose.worldFromCam(Vec3(a, a, s)), pose.worldFromCam(Vec3(-a, a, s))};
    LineBuilder glyph;
    for (int i = 0; i < 4; ++i) {
      glyph.add(o, corner[i], col);
      glyph.add(corner[i], corner[(i + 1) % 4], col);
    }
    const Vec3 tip = pose.worldFromCam(Vec3(0, -1.6 * a, s));
    glyph.add(corner[0], tip, col);
    glyph.add(tip, corner[1], col);
    const unsigned char red[3] = {255, 60, 60}, green[3] = {60, 220, 60}, blue[3] = {80, 120, 255};
    glyph.add(o, pose.worldFromCam(Vec3(kAxisLength, 0, 0)), red);
    glyph.add(o, pose.worldFromCam(Vec3(0, kAxisLength, 0)), green);
    glyph.add(o, pose.worldFromCam(Vec3(0, 0, kAxisLength)), blue);
    addProp(glyph.actor(2.0));
    Vec3 outward = o - rig_centre;
    outward.y() = 0;
    if (outward.norm() > 1e-6) outward = 0.15 * outward.normalized();
    addProp(label(cam.name, o + outward + Vec3(0, 0.25, 0), col[0] / 255.0, col[1] / 255.0, col[2] / 255.0));
    ++cameras_shown;
  }

  addHeights();
  addObjects();
  addRuler();

  // Landmarks: a sphere with its id, and a line down to the base plane that shows
  // where it stands.
  LineBuilder drops;
  const unsigned char drop_color[3] = {150, 130, 60};
  for (const Landmark& lm : landmarks.landmarks) {
    drops.add(lm.position, Vec3(lm.position.x(), 0, lm.position.z()), drop_color);
  }
  if (!landmarks.landmarks.empty()) addProp(drops.actor(1.0));
  for (const Landmark& lm : landmarks.landmarks) {
    addProp(sphereActor(lm.position, kLandmarkRadius, 1.0, 0.85, 0.2));
    addProp(label(lm.id, lm.position + Vec3(0, 0.12, 0), 1.0, 0.9, 0.4));
  }
}

void SceneView3D::Impl::addHeights() {
  cells_shown = samples_shown = 0;
  range.reset();
  std::vector<double> heights;
  for (const HeightCell& c : grid.cells) {
    if (c.count > 0) heights.push_back(c.mean);
  }
  for (const FloorSample& smp : samples) {
    if (smp.valid) heights.push_back(smp.point.y());
  }
  if (heights.empty()) return;
  // The heat map's range rule: whole cm, at least 2 cm, so a flat floor is not stretched.
  range = rangeOf(heights, 0.01, 0.02);
  auto rgb = [&](double h, unsigned char out[3]) {
    const QColor c = range->colorOf(h);
    out[0] = static_cast<unsigned char>(c.red());
    out[1] = static_cast<unsigned char>(c.green());
    out[2] = static_cast<unsigned char>(c.blue());
  };

  // Surface: one vertex per occupied cell centre at its mean height, quads between four
  // occupied neighbours, coloured per vertex.
  if (grid.cols > 1 && grid.rows > 1) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    std::vector<vtkIdType> id(grid.cells.size(), -1);
    for (size_t k = 0; k < grid.cells.size(); ++k) {
      const HeightCell& c = grid.cells[k];
      if (c.count == 0) continue;
      id[k] = points->InsertNextPoint(c.center_xz.x(), exaggeration * c.mean, c.center_xz.y());
      unsigned char col[3];
      rgb(c.mean, col);
      colors->InsertNextTypedTuple(col);
    }
    for (int r = 0; r + 1 < grid.rows; ++r) {
      for (int c = 0; c + 1 < grid.cols; ++c) {
        const vtkIdType q[4] = {id[size_t(r * grid.cols + c)], id[size_t(r * grid.cols + c + 1)],
                                id[size_t((r + 1) * grid.cols + c + 1)], id[size_t((r + 1) * grid.cols + c)]};
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[3] < 0) continue;
        quads->InsertNextCell(4, q);
        ++cells_shown;
      }
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(quads);
    poly->GetPointData()->SetScalars(colors);
    auto actor = actorOf(poly);
    actor->GetProperty()->SetAmbient(0.35);
    actor->GetProperty()->SetDiffuse(0.75);
    addProp(actor);
  }

  // Samples: small points a little above their measured heights, so the surface does not
  // hide them.
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    for (const FloorSample& smp : samples) {
      if (!smp.valid) continue;
      const vtkIdType i = points->InsertNextPoint(smp.point.x(), exaggeration * smp.point.y() + 0.004, smp.point.z());
      verts->InsertNextCell(1, &i);
      unsigned char col[3];
      rgb(smp.point.y(), col);
      for (unsigned char& v : col) v = static_cast<unsigned char>(std::min(255, v + 60));
      colors->InsertNextTypedTuple(col);
      ++samples_shown;
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetVerts(verts);
    poly->GetCellData()->SetScalars(colors);
    auto actor = actorOf(poly);
    actor->GetProperty()->SetPointSize(4.0f);
    actor->GetProperty()->LightingOff();
    addProp(actor);
  }

  // The colour bar, in mm.
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfTableValues(256);
  lut->SetRange(range->lo * 1000.0, range->hi * 1000.0);
  for (int i = 0; i < 256; ++i) {
    const QColor c = colorFor(i / 255.0);
    lut->SetTableValue(i, c.redF(), c.greenF(), c.blueF(), 1.0);
  }
  lut->Build();
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle("height (mm)");
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.0f");
  bar->SetMaximumWidthInPixels(70);
  bar->SetPosition(0.88, 0.1);
  bar->SetWidth(0.1);
  bar->SetHeight(0.8);
  bar->GetTitleTextProperty()->SetFontSize(12);
  bar->GetLabelTextProperty()->SetFontSize(11);
  bar->UnconstrainedFontSizeOn();
  addProp(bar);
}

void SceneView3D::Impl::addRuler() {
  if (!ruler) return;
  const Vec3 a(ruler->first.x(), exaggeration * ruler->first.y(), ruler->first.z());
  const Vec3 b(ruler->second.x(), exaggeration * ruler->second.y(), ruler->second.z());
  LineBuilder line;
  const unsigned char white[3] = {255, 255, 255};
  line.add(a, b, white);
  auto actor = line.actor(3.0);
  actor->PickableOff();
  addProp(actor);
  for (const Vec3& p : {a, b}) {
    auto dot = sphereActor(p, 0.012, 1, 1, 1);
    dot->PickableOff();
    addProp(dot);
  }
  const Vec3 d = ruler->second - ruler->first;
  char text[96];
  std::snprintf(text, sizeof text, "%.3f m  dh %+.0f mm", d.norm(), 1000.0 * d.y());
  auto l = label(text, 0.5 * (a + b) + Vec3(0, 0.08, 0), 1, 1, 1);
  l->PickableOff();
  addProp(l);
}

void SceneView3D::Impl::addObjects() {
  objects_shown = 0;
  constexpr int kSegments = 40;
  for (const ObjectModel& o : objects) {
    if (!(o.major > 0) || !(o.height > 0)) continue;
    // Footprint ellipse: major axis at angle_deg from +Z toward +X.
    const double a = o.angle_deg * std::numbers::pi / 180.0;
    const Vec3 major(std::sin(a), 0, std::cos(a)), minor(std::cos(a), 0, -std::sin(a));
    vtkNew<vtkPoints> points;
    for (int i = 0; i < kSegments; ++i) {
      const double t = 2 * std::numbers::pi * i / kSegments;
      const Vec3 p = Vec3(o.x, 0, o.z) + 0.5 * o.major * std::cos(t) * major + 0.5 * o.minor * std::sin(t) * minor;
      points->InsertNextPoint(p.x(), 0.0, p.z());
      points->InsertNextPoint(p.x(), exaggeration * o.height, p.z());
    }
    vtkNew<vtkCellArray> polys;
    for (int i = 0; i < kSegments; ++i) {
      const int j = (i + 1) % kSegments;
      const vtkIdType side[4] = {2 * i, 2 * j, 2 * j + 1, 2 * i + 1};
      polys->InsertNextCell(4, side);
    }
    std::vector<vtkIdType> top(kSegments);
    for (int i = 0; i < kSegments; ++i) top[size_t(i)] = 2 * i + 1;
    polys->InsertNextCell(kSegments, top.data());
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(polys);
    auto actor = actorOf(poly);
    const bool selected = o.id == selected_object;
    actor->GetProperty()->SetColor(selected ? 1.0 : 0.95, selected ? 0.9 : 0.55, selected ? 0.2 : 0.2);
    actor->GetProperty()->SetOpacity(selected ? 0.75 : 0.45);
    addProp(actor);
    // Outline of the footprint and the top, opaque, so the shape reads from any side.
    LineBuilder rims;
    const unsigned char rim[3] = {255, 170, 60};
    for (int i = 0; i < kSegments; ++i) {
      const int j = (i + 1) % kSegments;
      double p[3], q[3];
      for (int level = 0; level < 2; ++level) {
        points->GetPoint(2 * i + level, p);
        points->GetPoint(2 * j + level, q);
        rims.add(Vec3(p[0], p[1], p[2]), Vec3(q[0], q[1], q[2]), rim);
      }
    }
    addProp(rims.actor(selected ? 3.0 : 1.5));
    char text[64];
    std::snprintf(text, sizeof text, "#%d %.2f m", o.id, o.height);
    addProp(label(text, Vec3(o.x, exaggeration * o.height + 0.3, o.z), 1.0, 0.8, 0.4));
    ++objects_shown;
  }
}

SceneView3D::SceneView3D(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  qRegisterMetaType<Eigen::Vector3d>();
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setObjectName("vtkWidget");
  impl_->widget->setRenderWindow(impl_->window);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->GradientBackgroundOn();
  impl_->renderer->SetBackground(0.10, 0.11, 0.13);
  impl_->renderer->SetBackground2(0.30, 0.33, 0.38);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  impl_->window->GetInteractor()->SetInteractorStyle(style);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(impl_->widget);
  // Ctrl+click picks a point (the ruler); a plain click still rotates the view.
  impl_->owner = this;
  impl_->picker->SetTolerance(0.002);
  impl_->click->SetClientData(impl_.get());
  impl_->click->SetCallback([](vtkObject* caller, unsigned long, void* data, void*) {
    auto* impl = static_cast<Impl*>(data);
    auto* interactor = static_cast<vtkRenderWindowInteractor*>(caller);
    if (!interactor->GetControlKey()) return;
    const int* pos = interactor->GetEventPosition();
    const int h = impl->window->GetSize()[1];
    const double ratio = impl->widget->devicePixelRatioF();
    const QPoint widget_pos(int(pos[0] / ratio), int((h - 1 - pos[1]) / ratio));
    if (auto p = impl->owner->pickAt(widget_pos)) emit impl->owner->pointPicked(*p);
  });
  impl_->window->GetInteractor()->AddObserver(vtkCommand::LeftButtonPressEvent, impl_->click, 1.0);
  impl_->rebuild();
  resetCamera();
}

SceneView3D::~SceneView3D() = default;

void SceneView3D::setRig(const Rig& rig) {
  impl_->rig = rig;
  impl_->rebuild();
  impl_->render();
}

void SceneView3D::setLandmarks(const Landmarks& landmarks) {
  impl_->landmarks = landmarks;
  impl_->rebuild();
  impl_->render();
}

void SceneView3D::setTargetArea(const std::optional<TargetArea>& area) {
  impl_->area = area;
  impl_->rebuild();
  impl_->render();
}

void SceneView3D::setFloorHeights(const HeightGrid& grid, const std::vector<FloorSample>& samples) {
  impl_->grid = grid;
  impl_->samples = samples;
  impl_->rebuild();
  impl_->render();
}

void SceneView3D::clearFloorHeights() { setFloorHeights({}, {}); }

void SceneView3D::setHeightExaggeration(double exaggeration) {
  impl_->exaggeration = std::isfinite(exaggeration) && exaggeration > 0 ? exaggeration : 1.0;
  impl_->rebuild();
  impl_->render();
}

double SceneView3D::heightExaggeration() const { return impl_->exaggeration; }

void SceneView3D::setObjects(const std::vector<ObjectModel>& objects, int selected_id) {
  impl_->objects = objects;
  impl_->selected_object = selected_id;
  impl_->rebuild();
  impl_->render();
}

void SceneView3D::setRuler(const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& ends) {
  impl_->ruler = ends;
  impl_->rebuild();
  impl_->render();
}

std::optional<Eigen::Vector3d> SceneView3D::pickAt(const QPoint& widget_pos) {
  impl_->window->Render();  // the picker reads the current camera and geometry
  const double ratio = impl_->widget->devicePixelRatioF();
  const int h = impl_->window->GetSize()[1];
  const double x = widget_pos.x() * ratio, y = h - 1 - widget_pos.y() * ratio;
  if (!impl_->picker->Pick(x, y, 0.0, impl_->renderer) || impl_->picker->GetCellId() < 0) return std::nullopt;
  double p[3];
  impl_->picker->GetPickPosition(p);
  // The base plane is drawn a little below Y = 0: what is picked there is on the floor.
  const double y_world = p[1] < 0 && p[1] > -0.01 ? 0.0 : p[1] / impl_->exaggeration;
  return Eigen::Vector3d(p[0], y_world, p[2]);
}

std::optional<QPointF> SceneView3D::widgetFromWorld(const Eigen::Vector3d& point) {
  impl_->window->Render();
  vtkRenderer* r = impl_->renderer;
  r->SetWorldPoint(point.x(), impl_->exaggeration * point.y(), point.z(), 1.0);
  r->WorldToDisplay();
  double d[3];
  r->GetDisplayPoint(d);
  if (d[2] < 0 || d[2] > 1) return std::nullopt;
  const double ratio = impl_->widget->devicePixelRatioF();
  const int h = impl_->window->GetSize()[1];
  return QPointF(d[0] / ratio, (h - 1 - d[1]) / ratio);
}

int SceneView3D::shownSurfaceCells() const { return impl_->cells_shown; }
int SceneView3D::shownSamplePoints() const { return impl_->samples_shown; }
int SceneView3D::shownObjects() const { return impl_->objects_shown; }

std::optional<std::pair<double, double>> SceneView3D::heightRange() const {
  if (!impl_->range) return std::nullopt;
  return std::make_pair(impl_->range->lo, impl_->range->hi);
}

int SceneView3D::shownCameraCount() const { return impl_->cameras_shown; }
int SceneView3D::shownLandmarkCount() const { return int(impl_->landmarks.landmarks.size()); }

QWidget* SceneView3D::renderWidget() const { return impl_->widget; }

QImage SceneView3D::grabFramebuffer() { return impl_->widget->grabFramebuffer(); }

void SceneView3D::resetCamera() {
  // Look along the rig's mean viewing direction on the plane, from behind, above and a
  // little to the side, so that cameras, landmarks and the area are all in view.
  Vec3 forward(0, 0, 0);
  for (const RigCamera& cam : impl_->rig.cameras) {
    if (cam.pose) forward += cam.pose->rayToWorld(Vec3::UnitZ());
  }
  forward.y() = 0;
  if (forward.norm() < 1e-6) forward = Vec3::UnitZ();
  forward.normalize();
  const Vec3 up = Vec3::UnitY();
  const Vec3 side = forward.cross(up);
  double xmin, xmax, zmin, zmax, ymax;
  impl_->contentBounds(&xmin, &xmax, &zmin, &zmax, &ymax);
  const Vec3 focal((xmin + xmax) / 2, std::max(0.0, ymax) / 3, (zmin + zmax) / 2);
  const Vec3 eye = focal - 1.0 * forward + 0.9 * up + 0.35 * side;
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetFocalPoint(focal.x(), focal.y(), focal.z());
  camera->SetPosition(eye.x(), eye.y(), eye.z());
  camera->SetViewUp(0, 1, 0);
  // Fit to the content (not the padded grid, which would make everything small).
  double bounds[6] = {xmin, xmax, 0.0, std::max(ymax, 0.1), zmin, zmax};
  impl_->renderer->ResetCamera(bounds);
  impl_->renderer->ResetCameraClippingRange();
  impl_->render();
}

}  // namespace fslab::ui
