package org.stormslam.core.config;

/**
 * A configuration that cannot be used. The message starts with {@code source: key: } (or
 * {@code source: } for a file that is not YAML at all), so that the user knows what to edit.
 */
public class ConfigException extends RuntimeException {

  private static final long serialVersionUID = 1L;

  public ConfigException(String message) {
    super(message);
  }

  public ConfigException(String message, Throwable cause) {
    super(message, cause);
  }
}
