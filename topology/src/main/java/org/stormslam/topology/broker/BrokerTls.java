package org.stormslam.topology.broker;

import com.rabbitmq.client.ConnectionFactory;
import java.io.IOException;
import java.io.InputStream;
import java.net.URI;
import java.net.URISyntaxException;
import java.net.URLDecoder;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.security.GeneralSecurityException;
import java.security.KeyStore;
import java.security.cert.Certificate;
import java.security.cert.CertificateFactory;
import java.util.ArrayList;
import java.util.List;
import javax.net.ssl.SSLContext;
import javax.net.ssl.TrustManagerFactory;

/**
 * TLS to the broker for {@code amqps://} URLs: the broker's certificate is verified, chain and
 * host name, against the CA file named by the URL's {@code cacertfile} query parameter (the
 * parameter RabbitMQ's URI specification gives it; a PEM file, one or more certificates) or,
 * without it, the JVM's trust store. Deliberately not the client library's default for amqps,
 * which trusts any certificate.
 */
final class BrokerTls {

  static final String CA_PARAMETER = "cacertfile";

  private BrokerTls() {}

  /**
   * Sets {@code factory} from {@code amqpUrl}; for amqps, TLS verifying the broker. The URL's
   * query may name a {@code cacertfile=FILE} (only for amqps), nothing else.
   */
  static void setUri(ConnectionFactory factory, String amqpUrl) {
    URI uri;
    try {
      uri = new URI(amqpUrl);
    } catch (URISyntaxException e) {
      throw new IllegalArgumentException("not an AMQP URL"); // the URL holds the password
    }
    boolean tls = "amqps".equalsIgnoreCase(uri.getScheme());
    Path caFile = caFile(uri.getRawQuery());
    if (caFile != null && !tls) {
      throw new IllegalArgumentException("a " + CA_PARAMETER
          + " is for an amqps:// URL (TLS), not amqp://");
    }
    // setUri would make an amqps factory trust any certificate (and warn): it sees amqp://
    String plain = tls ? "amqp" + amqpUrl.substring("amqps".length()) : amqpUrl;
    try {
      factory.setUri(uri.getRawQuery() == null ? plain : plain.substring(0, plain.indexOf('?')));
    } catch (Exception e) {
      throw new IllegalArgumentException("not an AMQP URL");
    }
    if (tls) {
      if (uri.getPort() < 0) {
        factory.setPort(ConnectionFactory.DEFAULT_AMQP_OVER_SSL_PORT);
      }
      try {
        factory.useSslProtocol(context(caFile));
      } catch (IOException | GeneralSecurityException e) {
        throw new IllegalArgumentException("cannot use the broker's CA file " + caFile + ": "
            + Amqp.describe(e), e);
      }
      factory.enableHostnameVerification();
    }
  }

  private static Path caFile(String query) {
    if (query == null) {
      return null;
    }
    Path caFile = null;
    for (String pair : query.split("&")) {
      int eq = pair.indexOf('=');
      String key = eq < 0 ? pair : pair.substring(0, eq);
      if (!key.equals(CA_PARAMETER) || eq < 0) {
        throw new IllegalArgumentException("the AMQP URL's query may only name a "
            + CA_PARAMETER + "=FILE, not " + key);
      }
      caFile = Path.of(URLDecoder.decode(pair.substring(eq + 1), StandardCharsets.UTF_8));
    }
    return caFile;
  }

  private static SSLContext context(Path caFile) throws IOException, GeneralSecurityException {
    TrustManagerFactory trust =
        TrustManagerFactory.getInstance(TrustManagerFactory.getDefaultAlgorithm());
    if (caFile == null) {
      trust.init((KeyStore) null);
    } else {
      List<Certificate> cas = new ArrayList<>();
      try (InputStream in = Files.newInputStream(caFile)) {
        cas.addAll(CertificateFactory.getInstance("X.509").generateCertificates(in));
      }
      if (cas.isEmpty()) {
        throw new GeneralSecurityException("no certificate in it");
      }
      KeyStore store = KeyStore.getInstance(KeyStore.getDefaultType());
      store.load(null, null);
      for (int i = 0; i < cas.size(); i++) {
        store.setCertificateEntry("ca-" + i, cas.get(i));
      }
      trust.init(store);
    }
    SSLContext context = SSLContext.getInstance("TLS");
    context.init(null, trust.getTrustManagers(), null);
    return context;
  }
}
