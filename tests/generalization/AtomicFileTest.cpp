#include <cw/generalization/AtomicFile.h>

#include <csignal>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_directory = fs::temp_directory_path() /
                      ("cw_atomic_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(m_directory);
        fs::create_directories(m_directory);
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
    // 240 characters: a legal name, but "." + name + ".tmp<pid>-<random>" would pass NAME_MAX (255).
    const fs::path path = m_directory / (std::string(236, 'n') + ".txt");
    writePlain(path, "old");
    ASSERT_EQ(readText(path), "old");
    EXPECT_NO_THROW(writeFileAtomically(path, std::string_view("new")));
    EXPECT_EQ(readText(path), "new");
    EXPECT_EQ(files().size(), 1u);
}

}  // namespace
}  // namespace cw::generalization
