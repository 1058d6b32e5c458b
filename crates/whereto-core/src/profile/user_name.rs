//! The rule for a user name.

/// Longest user name, in characters.
pub const MAX_USER_NAME: usize = 64;

/// Check a user name: 1–64 characters, no control characters, no blank at either end.
/// Returns the name.
pub fn validate_user_name(name: &str) -> Result<String, &'static str> {
    let n = name.chars().count();
    if n == 0 {
        return Err("must not be empty");
    }
    if n > MAX_USER_NAME {
        return Err("must be at most 64 characters");
    }
    if name.chars().any(char::is_control) {
        return Err("must not contain control characters");
    }
    if name.trim() != name {
        return Err("must not start or end with a blank");
    }
    Ok(name.to_string())
}
