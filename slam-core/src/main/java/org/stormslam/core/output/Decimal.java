package org.stormslam.core.output;

import java.math.BigDecimal;

/**
 * Numbers as text for the files this project writes: the shortest decimal that parses back to
 * the same value, never in exponent form (CARMEN and map tools expect plain decimals), and
 * {@code nan}, {@code inf}, {@code -inf} for the special values, which {@link LineInput} (and
 * Python's {@code float}) read back.
 */
final class Decimal {

  private Decimal() {}

  static String plain(double v) {
    return Double.isFinite(v) ? plain(Double.toString(v)) : special(v);
  }

  static String plain(float v) {
    return Float.isFinite(v) ? plain(Float.toString(v)) : special(v);
  }

  private static String plain(String javaText) {
    return javaText.indexOf('E') < 0
        ? javaText
        : new BigDecimal(javaText).stripTrailingZeros().toPlainString();
  }

  private static String special(double v) {
    return Double.isNaN(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  }
}
