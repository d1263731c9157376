#include <cw/core/AtomicFile.h>

#include <csignal>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cw/core/Error.h>

#include "TestData.h"

namespace cw {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_directory = test::scratchDirectory(std::string("AtomicFile.") + info->name());
    }
    void TearDown() override { fs::remove_all(m_directory); }

    std::set<std::string> files() const {
        std::set<std::string> names;
        for (const auto& entry : fs::directory_iterator(m_directory)) names.insert(entry.path().filename().string());
        return names;
    }

    fs::path m_directory;
};

std::string readText(const fs::path& path) {
    std::ifstream stream(path, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

void writePlain(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST_F(AtomicFile, ReplacesTheContentWhole) {
    const fs::path path = m_directory / "out.txt";
    writeFileAtomically(path, std::string_view("a long first content that is longer than the second"));
    EXPECT_EQ(readText(path), "a long first content that is longer than the second");
    writeFileAtomically(path, std::string_view("short"));
    EXPECT_EQ(readText(path), "short");  // no tail of the old content

    const std::vector<std::byte> bytes{std::byte{0}, std::byte{0xff}, std::byte{'\n'}};
    writeFileAtomically(path, std::span<const std::byte>(bytes));
    EXPECT_EQ(readText(path), std::string("\0\xff\n", 3));

    writeFileAtomically(path, std::string_view());
    EXPECT_TRUE(fs::exists(path));
    EXPECT_EQ(fs::file_size(path), 0u);
    EXPECT_EQ(files(), std::set<std::string>{"out.txt"});
}

TEST_F(AtomicFile, ProduceCallbackWritesTheTemporaryBesideTheTarget) {
    const fs::path path = m_directory / "produced.bin";
    writePlain(path, "old");
    fs::path seen;
    writeFileAtomically(path, [&](const fs::path& temporary) {
        seen = temporary;
        EXPECT_FALSE(fs::exists(temporary));
        writePlain(temporary, "new");
        EXPECT_EQ(readText(path), "old");  // readers still see the old file
    });
    EXPECT_EQ(seen.parent_path(), m_directory);
    EXPECT_NE(seen, path);
    EXPECT_EQ(readText(path), "new");
    EXPECT_EQ(files(), std::set<std::string>{"produced.bin"});
}

TEST_F(AtomicFile, ThrowingProduceLeavesNothing) {
    const fs::path path = m_directory / "never.bin";
    try {
        writeFileAtomically(path, [&](const fs::path& temporary) {
            writePlain(temporary, "half of it");
            throw std::logic_error("writer gave up");
        });
        FAIL() << "no exception";
    } catch (const std::logic_error& error) {
        EXPECT_STREQ(error.what(), "writer gave up");  // passed on unchanged
    }
    EXPECT_TRUE(files().empty());
}

TEST_F(AtomicFile, ThrowingProduceLeavesTheOldFileUntouched) {
    const fs::path path = m_directory / "kept.txt";
    writePlain(path, "old content");
    EXPECT_THROW(writeFileAtomically(path,
                                     [&](const fs::path& temporary) {
                                         writePlain(temporary, "new");
                                         throw std::runtime_error("disk on fire");
                                     }),
                 std::runtime_error);
    EXPECT_EQ(readText(path), "old content");
    EXPECT_EQ(files(), std::set<std::string>{"kept.txt"});
}

TEST_F(AtomicFile, ProduceWritingNothingThrowsNamingThePath) {
    const fs::path path = m_directory / "empty.bin";
    try {
        writeFileAtomically(path, [](const fs::path&) {});
        FAIL() << "no exception";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    }
    EXPECT_TRUE(files().empty());
}

TEST_F(AtomicFile, FailedWriteLeavesTheOldFileAndNoTemporary) {
    // A file size limit makes write() fail part-way, like a full disk.
    const fs::path path = m_directory / "limited.txt";
    writePlain(path, "old content");
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved;
    limited.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
    std::string message;
    try {
        writeFileAtomically(path, std::string(100000, 'x'));
    } catch (const std::runtime_error& error) {
        message = error.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previousHandler);
    EXPECT_NE(message.find(path.string()), std::string::npos) << "message: " << message;
    EXPECT_EQ(readText(path), "old content");
    EXPECT_EQ(files(), std::set<std::string>{"limited.txt"});
}

TEST_F(AtomicFile, MissingDirectoryThrowsNamingThePath) {
    const fs::path path = m_directory / "missing" / "out.txt";
    try {
        writeFileAtomically(path, std::string_view("x"));
        FAIL() << "no exception";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    }
    EXPECT_TRUE(files().empty());
}

TEST_F(AtomicFile, TargetThatIsADirectoryStaysAndNoTemporaryRemains) {
    const fs::path path = m_directory / "taken";
    fs::create_directories(path / "inside");
    EXPECT_THROW(writeFileAtomically(path, std::string_view("x")), std::runtime_error);
    EXPECT_THROW(writeFileAtomically(path, [](const fs::path& temporary) { writePlain(temporary, "x"); }),
                 std::runtime_error);
    EXPECT_TRUE(fs::is_directory(path / "inside"));
    EXPECT_EQ(files(), std::set<std::string>{"taken"});
}

TEST_F(AtomicFile, LongFileNamesStillWork) {
    // 240 characters: a legal name, but "." + name + ".cwtmp-<pid>-<random>" would pass NAME_MAX (255).
    const fs::path path = m_directory / (std::string(236, 'n') + ".txt");
    writePlain(path, "old");
    ASSERT_EQ(readText(path), "old");
    EXPECT_NO_THROW(writeFileAtomically(path, std::string_view("new")));
    EXPECT_EQ(readText(path), "new");
    EXPECT_EQ(files().size(), 1u);
}


/// Runs `body` in a child process; `body` ends by killing itself with SIGKILL (while its writer is
/// alive), as `kill -9` of a run would.
template <typename Body>
void inAKilledChild(Body body) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        body();
        ::_exit(0);  // a body that did not kill itself: the assertion below fails
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

TEST_F(AtomicFile, AWriterKilledMidWayLeavesTheOldFileAndTheNextWriteRemovesItsTemporary) {
    const fs::path path = m_directory / "scene.cwscene";
    writePlain(path, "old scene");
    inAKilledChild([&] {
        AtomicFileWriter writer(path);
        writer.write(std::string(200000, 's'));  // part of it reached the temporary
        writer.flush();
        ::raise(SIGKILL);
    });
    std::set<std::string> left = files();
    ASSERT_EQ(left.size(), 2u) << "the killed writer's temporary is there";
    EXPECT_EQ(readText(path), "old scene") << "readers never saw a part";
    for (const std::string& name : left) {
        if (name != "scene.cwscene") {
            EXPECT_TRUE(isAtomicTemporaryName(name)) << name;
        }
    }

    writeFileAtomically(path, std::string_view("new scene"));
    EXPECT_EQ(readText(path), "new scene");
    EXPECT_EQ(files(), std::set<std::string>{"scene.cwscene"}) << "the dead writer's temporary was removed";
}

TEST_F(AtomicFile, StaleTemporariesOfOtherTargetsAndOfLiveWritersStay) {
    const fs::path path = m_directory / "a.json";
    inAKilledChild([&] {
        AtomicFileWriter writer(m_directory / "b.json");
        writer.write(std::string_view("b"));
        writer.flush();
        ::raise(SIGKILL);
    });
    AtomicFileWriter live(path);  // this process is alive: its temporary is in use
    live.write(std::string_view("x"));
    live.flush();
    EXPECT_EQ(removeStaleTemporaries(path), 0u);
    EXPECT_EQ(files().size(), 2u);
    live.commit();
    EXPECT_EQ(removeStaleTemporaries(m_directory / "b.json"), 1u);
    EXPECT_EQ(files(), std::set<std::string>{"a.json"});
}

TEST_F(AtomicFile, StreamedWriterAppearsOnlyAtCommit) {
    const fs::path path = m_directory / "session.csv";
    {
        AtomicFileWriter writer(path);
        for (int i = 0; i < 10000; ++i) writer.write("row " + std::to_string(i) + "\n");
        writer.flush();
        EXPECT_FALSE(fs::exists(path));
        EXPECT_EQ(files().size(), 1u);
        writer.commit();
        EXPECT_FALSE(writer.isOpen());
        EXPECT_THROW(writer.write(std::string_view("late")), Error);
        EXPECT_THROW(writer.commit(), Error);
    }
    const std::string text = readText(path);
    EXPECT_EQ(text.substr(0, 6), "row 0\n");
    EXPECT_EQ(text.size(), std::size_t(88890));
    EXPECT_EQ(files(), std::set<std::string>{"session.csv"});
}

TEST_F(AtomicFile, AWriterDestroyedWithoutCommitLeavesNothing) {
    const fs::path path = m_directory / "aborted.csv";
    {
        AtomicFileWriter writer(path);
        writer.write(std::string(100000, 'a'));
        AtomicFileWriter moved = std::move(writer);  // the temporary moves with it, once
        EXPECT_FALSE(writer.isOpen());
    }
    EXPECT_TRUE(files().empty());
}

TEST_F(AtomicFile, TemporariesKeepTheExtensionForWritersThatPickTheFormatByIt) {
    const fs::path path = m_directory / "frame.png";
    writeFileAtomically(path, [&](const fs::path& temporary) {
        EXPECT_EQ(temporary.extension(), ".png");
        EXPECT_TRUE(isAtomicTemporaryName(temporary.filename().string())) << temporary;
        writePlain(temporary, "png");
        writePlain(temporary.string() + "-journal", "a sidecar");  // as SQLite (GeoPackage) leaves one
    });
    EXPECT_EQ(files(), std::set<std::string>{"frame.png"});
}

TEST_F(AtomicFile, SeveralFilesAreWrittenWholeInTheOrderGiven) {
    const fs::path report = m_directory / "report.json", wall = m_directory / "wall.json";
    writePlain(wall, "old wall");
    const std::vector<FileContent> both{{report, "report"}, {wall, "new wall"}};
    writeFilesAtomically(both);
    EXPECT_EQ(readText(report), "report");
    EXPECT_EQ(readText(wall), "new wall");

    // One target that cannot be written (a folder is in its way): nothing is replaced.
    fs::create_directories(m_directory / "blocked" / "inside");
    const std::vector<FileContent> blocked{{m_directory / "missing" / "x.json", "x"}, {wall, "newer wall"}};
    EXPECT_THROW(writeFilesAtomically(blocked), Error);
    EXPECT_EQ(readText(wall), "new wall");
    EXPECT_EQ(files(), (std::set<std::string>{"blocked", "report.json", "wall.json"}));
}

}  // namespace
}  // namespace cw
