// Opens an archive (every checksum verified, the metadata decompressed) and prints its section count.
#include <exception>
#include <iostream>

#include "format/archive/scene_archive.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: count_sections ARCHIVE\n";
        return 2;
    }
    try {
        const cylacc::SceneArchive scene = cylacc::SceneArchive::open(argv[1]);
        std::cout << scene.archive().sections().size() << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "count_sections: " << e.what() << "\n";
        return 1;
    }
}
