#pragma once
// `hilsim-world`: serve a world over the world protocol (runtime/world_server.h).
//   hilsim-world [--listen HOST:PORT] [--sim-rate HZ] [--quiet] WORLD
// WORLD is a world file (worlds/obstacles.xml, by name or path) or a
// scenario whose `world:` section says what to serve (file, objects,
// terrain, sounds, areas). Default listen address 127.0.0.1:14700.
namespace hilsim::runtime {
int world_command(int argc, char** argv);
}
