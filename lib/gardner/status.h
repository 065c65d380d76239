// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The one way a gardner function says "done, or why not": a Status (OK,
/// or a failure with its message and the exit status a program should end
/// with), or an Expected<T> (a value, or a failed Status).  In the spirit
/// of C++23's std::expected and absl::StatusOr, and small on purpose.
/// Nothing in the libraries, the plug-in or the tools reports an error in
/// another way; only a program's main() turns a Status into an exit.
///
///     Expected<GardnerTexture> tex = GardnerTexture::Create(params);
///     if (!tex)
///         return tex.status().prefixed("scene.json: ");
///     double T = tex->eval2d(X, Y, Footprint());
///
/// Messages follow docs/errors.md: lower case, no program name and no full
/// stop; they name what is wrong, quote the value and say what is accepted.
/// A caller that knows where the value came from adds it in front with
/// prefixed().

#include <cassert>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace gardner {

/// OK, or a failure: its message and the exit status a program should end
/// with (1 for a failed run, 2 for a bad command line).
class [[nodiscard]] Status {
public:
    /// OK.
    Status() = default;

    /// A failure with `message` and exit status 1.
    static Status error(std::string message, int exit_status = 1)
    {
        return Status(std::move(message), exit_status);
    }
    /// A bad command line: exit status 2.
    static Status usage(std::string message)
    {
        return Status(std::move(message), 2);
    }

    bool ok() const { return m_exit_status == 0; }
    /// Empty when ok().
    const std::string& message() const { return m_message; }
    /// 0 when ok(), else 1 or what error() was given.
    int exit_status() const { return m_exit_status; }

    /// The same failure with `prefix` in front of its message (where the
    /// value came from: "key 'gain': ", "scene.json: "); OK stays OK.
    Status prefixed(std::string_view prefix) const
    {
        if (ok())
            return *this;
        return Status(std::string(prefix) + m_message, m_exit_status);
    }

private:
    Status(std::string message, int exit_status)
        : m_message(std::move(message))
        , m_exit_status(exit_status != 0 ? exit_status : 1)
    {
    }

    std::string m_message;
    int m_exit_status = 0;
};

/// A value, or the failed Status that says why there is none.  Built from
/// either; a failure must not be built from an OK Status.
template<class T> class [[nodiscard]] Expected {
public:
    Expected(T value)
        : m_value(std::move(value))
    {
    }
    Expected(Status failure)
        : m_status(std::move(failure))
    {
        assert(!m_status.ok());
    }

    bool ok() const { return m_value.has_value(); }
    explicit operator bool() const { return ok(); }
    /// OK when there is a value.
    const Status& status() const { return m_status; }

    /// The value; only when ok().
    T& value() & { return *m_value; }
    const T& value() const& { return *m_value; }
    T&& value() && { return std::move(*m_value); }
    T& operator*() & { return *m_value; }
    const T& operator*() const& { return *m_value; }
    T&& operator*() && { return std::move(*m_value); }
    T* operator->() { return &*m_value; }
    const T* operator->() const { return &*m_value; }

private:
    std::optional<T> m_value;
    Status m_status;
};

}  // namespace gardner
