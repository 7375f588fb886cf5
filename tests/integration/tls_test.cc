// TLS and mutual TLS on a real coordinator, with certificates made by OpenSSL in the test.
#include <cstdlib>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/coordinator_fixture.h"

namespace stitchlab {
namespace {

// A CA, and a server and a client certificate it signed (server name "localhost").
void MakeCertificates(const testing::TempDir& dir) {
  const std::string d = dir.path();
  const std::string script =
      "cd " + d + " && " +
      "openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days 1 "
      "-subj /CN=stitchlab-test-ca 2>/dev/null && "
      "openssl req -newkey rsa:2048 -nodes -keyout server.key -out server.csr "
      "-subj /CN=localhost 2>/dev/null && "
      "printf 'subjectAltName=DNS:localhost,IP:127.0.0.1' > san.ext && "
      "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
      "-out server.pem -days 1 -extfile san.ext 2>/dev/null && "
      "openssl req -newkey rsa:2048 -nodes -keyout client.key -out client.csr "
      "-subj /CN=worker 2>/dev/null && "
      "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
      "-out client.pem -days 1 2>/dev/null";
  ASSERT_EQ(std::system(script.c_str()), 0) << "openssl failed";
}

grpc::Status ListSweeps(const ChannelOptions& options) {
  auto channel = MakeChannel(options);
  if (!channel.ok()) return grpc::Status(grpc::StatusCode::INTERNAL, "no channel");
  auto stub = v1::UserService::NewStub(*channel);
  grpc::ClientContext context;
  PrepareContext(&context, testing::kUserToken, 10'000);
  v1::ListSweepsResponse response;
  return stub->ListSweeps(&context, {}, &response);
}

class TlsTest : public testing::CoordinatorFixture {
 protected:
  void SetUp() override {
    MakeCertificates(certs_);
    CoordinatorFixture::SetUp();
  }
  void Customize(server::CoordinatorOptions& options) override {
    options.listen = "localhost:0";
    options.tls.cert_path = certs_.File("server.pem");
    options.tls.key_path = certs_.File("server.key");
    if (mutual_) options.tls.client_ca_path = certs_.File("ca.pem");
  }
  ChannelOptions Tls() const {
    ChannelOptions options;
    options.address = coordinator_->address();
    options.tls_ca_path = certs_.File("ca.pem");
    return options;
  }
  testing::TempDir certs_;
  bool mutual_ = false;
};

TEST_F(TlsTest, TlsClientConnectsAndPlaintextClientIsRefused) {
  grpc::Status s = ListSweeps(Tls());
  EXPECT_TRUE(s.ok()) << s.error_message();
  ChannelOptions plaintext;
  plaintext.address = coordinator_->address();
  EXPECT_EQ(ListSweeps(plaintext).error_code(), grpc::StatusCode::UNAVAILABLE);
}

class MutualTlsTest : public TlsTest {
 protected:
  MutualTlsTest() { mutual_ = true; }
};

TEST_F(MutualTlsTest, ClientWithoutCertificateIsRefused) {
  EXPECT_EQ(ListSweeps(Tls()).error_code(), grpc::StatusCode::UNAVAILABLE);
  ChannelOptions with_cert = Tls();
  with_cert.tls_cert_path = certs_.File("client.pem");
  with_cert.tls_key_path = certs_.File("client.key");
  grpc::Status s = ListSweeps(with_cert);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

}  // namespace
}  // namespace stitchlab
