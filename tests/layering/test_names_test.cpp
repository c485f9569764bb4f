// Every Catch2 case becomes a ctest entry named after it (catch_discover_tests). CMake splits a
// name at ';', so a case whose name holds one gets an entry that filters for a name no case has:
// it runs nothing and passes. No case name may hold one.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

TEST_CASE("no test case name holds a semicolon, which would make its ctest entry run nothing") {
    const std::filesystem::path tests = std::filesystem::path(CYLACC_SOURCE_DIR) / "tests";
    const std::regex test_case(R"(TEST_CASE\(\s*"((?:[^"\\]|\\.)*)\")");
    std::vector<std::string> bad;
    std::size_t cases = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(tests)) {
        if (entry.path().extension() != ".cpp") continue;
        std::ifstream in(entry.path());
        std::stringstream text;
        text << in.rdbuf();
        const std::string source = text.str();
        for (std::sregex_iterator it(source.begin(), source.end(), test_case), end; it != end; ++it) {
            ++cases;
            if ((*it)[1].str().find(';') != std::string::npos)
                bad.push_back(entry.path().filename().string() + ": " + (*it)[1].str());
        }
    }
    INFO(cases << " cases read");
    CHECK(cases > 500);
    for (const std::string& b : bad) FAIL_CHECK(b);
}
