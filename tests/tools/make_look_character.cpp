// make_look_character DIR: writes the hand-made textured character (tests/look_character.h)
// into DIR: character.gltf with character_skin.png beside it, character.glb, and its rig as
// character.skel and character.weights.
#include "tests/look_character.h"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_look_character DIR\n";
    return 1;
  }
  try {
    a3d::test::write_look_character(argv[1]);
  } catch (const std::exception& error) {
    std::cerr << "make_look_character: " << error.what() << '\n';
    return 3;
  }
  return 0;
}
