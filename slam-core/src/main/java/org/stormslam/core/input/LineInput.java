package org.stormslam.core.input;

import java.io.BufferedReader;
import java.io.Closeable;
import java.io.IOException;
import java.nio.charset.CharacterCodingException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.regex.Pattern;

/**
 * A UTF-8 text file read line by line that knows where it is, so that every parse error names
 * {@code file:line}. Shared by all the text readers of this project.
 *
 * <p>Numbers follow one strict syntax, the same for every reader (and for the Python gateway):
 * a decimal literal ({@code [+-]digits[.digits][(e|E)[+-]digits]}) or, case-insensitively,
 * {@code nan}, {@code inf}, {@code infinity} with an optional sign. Java's extras (hexadecimal
 * literals, {@code f}/{@code d} suffixes, surrounding blanks) are rejected.
 */
public final class LineInput implements Closeable {

  private static final Pattern BLANKS = Pattern.compile("\\s+");

  private final Path file;
  private final BufferedReader in;
  private int lineNumber;

  private LineInput(Path file, BufferedReader in) {
    this.file = file;
    this.in = in;
  }

  public static LineInput open(Path file) throws IOException {
    return new LineInput(file, Files.newBufferedReader(file, StandardCharsets.UTF_8));
  }

  /** The next line (without its terminator), or null at the end of the file. */
  public String nextLine() throws IOException {
    String line;
    try {
      line = in.readLine();
    } catch (CharacterCodingException e) {
      lineNumber++;
      throw error("not UTF-8 text (at or after this line)");
    }
    if (line != null) {
      lineNumber++;
    }
    return line;
  }

  /** 1-based number of the line last returned by {@link #nextLine}. */
  public int lineNumber() {
    return lineNumber;
  }

  public Path file() {
    return file;
  }

  /** The fields of a line separated by blanks (spaces, tabs); empty for a blank line. */
  public static String[] splitOnBlanks(String line) {
    String trimmed = line.strip();
    return trimmed.isEmpty() ? new String[0] : BLANKS.split(trimmed);
  }

  /** An error on the line last read. */
  public LogFormatException error(String reason) {
    return new LogFormatException(file, lineNumber, reason);
  }

  /** Fails unless the line has exactly {@code expected} fields. */
  public void expectFieldCount(String[] fields, int expected, String what)
      throws LogFormatException {
    if (fields.length != expected) {
      throw error(what + ": expected " + expected + " fields, found " + fields.length);
    }
  }

  public double parseDouble(String token, String field) throws LogFormatException {
    if (!isNumber(token)) {
      throw notANumber(token, field);
    }
    String special = special(token);
    return Double.parseDouble(special != null ? special : token);
  }

  /** Whether {@code token} is a number in the syntax above. */
  public static boolean isNumber(String token) {
    if (special(token) != null) {
      return true;
    }
    try {
      if (isDecimal(token)) {
        Double.parseDouble(token);
        return true;
      }
    } catch (NumberFormatException e) {
      // falls through: characters of a literal in a malformed arrangement
    }
    return false;
  }

  /** Parses straight to the nearest float32 (not via double, which could round twice). */
  public float parseFloat(String token, String field) throws LogFormatException {
    String special = special(token);
    if (special != null) {
      return Float.parseFloat(special);
    }
    try {
      if (isDecimal(token)) {
        return Float.parseFloat(token);
      }
    } catch (NumberFormatException e) {
      // falls through to the error below
    }
    throw notANumber(token, field);
  }

  public int parseInt(String token, String field) throws LogFormatException {
    try {
      return Integer.parseInt(token);
    } catch (NumberFormatException e) {
      throw error(field + ": '" + token + "' is not a whole number");
    }
  }

  private LogFormatException notANumber(String token, String field) {
    return error(field + ": '" + token + "' is not a number");
  }

  /** Java's spelling of nan/inf/infinity (any case, optional sign), or null for other text. */
  private static String special(String token) {
    String t = token.toLowerCase(java.util.Locale.ROOT);
    String sign = "";
    if (t.startsWith("+") || t.startsWith("-")) {
      sign = t.substring(0, 1);
      t = t.substring(1);
    }
    if (t.equals("nan")) {
      return "NaN";
    }
    if (t.equals("inf") || t.equals("infinity")) {
      return sign + "Infinity";
    }
    return null;
  }

  /**
   * Only the characters of a decimal literal; {@code Double.parseDouble} then rejects the
   * malformed arrangements of them ("1e", "--1", "1.2.3").
   */
  private static boolean isDecimal(String token) {
    if (token.isEmpty()) {
      return false;
    }
    boolean digit = false;
    for (int i = 0; i < token.length(); i++) {
      char c = token.charAt(i);
      if (c >= '0' && c <= '9') {
        digit = true;
      } else if (c != '.' && c != 'e' && c != 'E' && c != '+' && c != '-') {
        return false;
      }
    }
    return digit;
  }

  @Override
  public void close() throws IOException {
    in.close();
  }
}
