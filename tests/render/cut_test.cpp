// A cut through a scene: which spheres and walls a section drawing keeps, and how a cut is written.
#include "render/cut.hpp"

#include <catch2/catch.hpp>

using namespace ballast;

TEST_CASE("a cut is read as AXIS:POSITION:THICKNESS and refused otherwise", "[render][cut]") {
  const auto cut = render::parse_cut("y:0.25:0.3");
  REQUIRE(cut);
  CHECK(cut->axis == 1);
  CHECK(cut->position == 0.25);
  CHECK(cut->thickness == 0.3);
  CHECK(render::cut_text(*cut) == "y:0.25:0.3");
  CHECK(render::parse_cut("z:-1:2")->axis == 2);
  for (const char* bad : {"", "y", "y:0", "w:0:1", "y:0:0", "y:0:-1", "y:nan:1", "y:0:inf", "y:0:1x", "Y:0:1"}) {
    INFO(bad);
    CHECK_FALSE(render::parse_cut(bad));
  }
}

TEST_CASE("a cut keeps the spheres whose centres lie in its slab, and the walls that reach it",
          "[render][cut]") {
  render::SphereSet spheres;
  for (double y : {-0.4, -0.15, 0.0, 0.15, 0.4}) {
    spheres.centre.push_back(engine::Vec3(0.0, y, 0.1));
    spheres.radius.push_back(0.02);
    spheres.body_id.push_back(static_cast<std::uint32_t>(spheres.centre.size()));
    spheres.size.push_back(0.04);
  }
  const render::Cut cut{1, 0.0, 0.3};
  const render::SphereSet kept = render::spheres_in_cut(spheres, cut);
  REQUIRE(kept.count() == 3);  // |y| <= 0.15: the boundary belongs to the slab
  CHECK(kept.body_id == std::vector<std::uint32_t>{2, 3, 4});
  CHECK(kept.size.size() == 3);
  CHECK(kept.velocity.empty());  // not given, not made up

  // A floor (along the cut) stays; an end plane across it would cover the view and goes; of three sleepers
  // along y the middle one, cut through, stays and the two beside it go; a long mesh spanning the slab stays.
  const auto wall_of = [](auto shape) {
    engine::WallSpec wall;
    wall.shape = shape;
    return wall;
  };
  const auto mesh_at = [&](double y0, double y1) {
    engine::MeshShape m;
    m.mesh.vertices = {engine::Vec3(-1, y0, 0), engine::Vec3(1, y0, 0), engine::Vec3(0, y1, 0.2)};
    m.mesh.triangles = {{0, 1, 2}};
    return wall_of(m);
  };
  const std::vector<engine::WallSpec> walls = {
      wall_of(engine::PlaneShape{engine::Vec3::Zero(), engine::Vec3::UnitZ()}),
      wall_of(engine::PlaneShape{engine::Vec3(0, -0.9, 0), engine::Vec3::UnitY()}),
      mesh_at(-0.76, -0.44), mesh_at(-0.16, 0.16), mesh_at(0.44, 0.76), mesh_at(-1.0, 1.0)};
  const std::vector<engine::WallSpec> drawn = render::walls_in_cut(walls, cut);
  REQUIRE(drawn.size() == 3);
  CHECK(std::holds_alternative<engine::PlaneShape>(drawn[0].shape));
  CHECK(std::get<engine::MeshShape>(drawn[1].shape).mesh.vertices[0].y() == -0.16);
  CHECK(std::get<engine::MeshShape>(drawn[2].shape).mesh.vertices[0].y() == -1.0);
}
