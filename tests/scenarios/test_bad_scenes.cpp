// The corpus of malformed scenes (tests/data/bad_scenes): each stops before the first step
// with its own message (the first line of each file, "# expect: ...") and writes nothing.

#include "support.hpp"

#include "session.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace pellet;

namespace {

std::string expectation(const std::filesystem::path& p)
{
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    const std::string tag = "# expect: ";
    return line.rfind(tag, 0) == 0 ? line.substr(tag.size()) : "";
}

std::vector<std::filesystem::path> badScenes()
{
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() / "tests/data/bad_scenes"))
        if (e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

TEST(BadScenes, EachGivesItsOwnClearErrorAndWritesNothing)
{
    const auto scenes = badScenes();
    ASSERT_GE(scenes.size(), 30u);
    test::TempDir dir("bad");
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir.path); // default outputs would land here
    std::set<std::string> messages;
    for (const auto& path : scenes) {
        const std::string expect = expectation(path);
        ASSERT_FALSE(expect.empty()) << path << " has no '# expect:' line";
        std::string message;
        try {
            Session s = runScene(path, {});
            ADD_FAILURE() << path.filename() << " was accepted";
        } catch (const SceneError& e) {
            message = e.what();
            // Errors found while reading name the file and the line.
            const bool foundAfterInsertion = message.find("no [[interaction]]") != std::string::npos ||
                                             message.find("no particles") != std::string::npos ||
                                             message.find("stability limit") != std::string::npos;
            if (!foundAfterInsertion) {
                EXPECT_NE(message.find(path.string() + ":"), std::string::npos) << message;
            }
        } catch (const SetupError& e) {
            message = e.what();
        }
        EXPECT_NE(message.find(expect), std::string::npos)
            << path.filename() << "\n  expected: " << expect << "\n  got: " << message;
        messages.insert(message);
        EXPECT_TRUE(std::filesystem::is_empty(dir.path)) << path.filename() << " left a file behind";
    }
    EXPECT_EQ(messages.size(), scenes.size()); // every case its own message
    std::filesystem::current_path(cwd);
}
